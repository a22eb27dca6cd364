// The field checks and the box codec every message codec of coco_transport uses (codec.cpp,
// codec_planning.cpp, codec_services.cpp). Internal to coco_transport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "coco/transport/codec.h"

namespace coco::transport::detail {

/// Throws InvalidMessage naming `field` unless v is finite.
void CheckFinite(double v, const std::string& field);
/// Throws InvalidMessage naming `field` unless v is finite and > 0.
void CheckPositive(double v, const std::string& field);
/// Throws InvalidMessage naming `field` unless the count n equals the array's size.
void CheckCount(int32_t n, size_t actual, const std::string& field);
coco_lcm::box_t EncodeBox(const core::Box& b);
/// Throws InvalidMessage naming `field` on a non-finite or negative extent.
core::Box DecodeBox(const coco_lcm::box_t& m, const std::string& field);

}  // namespace coco::transport::detail
