// Arithmetic that turns token logprobs into distributions over options. Pure functions.
#pragma once

#include <string>
#include <vector>

#include "coco/llm/openai.h"

namespace coco::llm {

/// Display order for cyclic order k of `orders` over n options: position j shows option
/// (j + shift) % n with shift = floor(k n / orders). Returns the option index per position.
std::vector<size_t> CyclicOrder(size_t n, int k, int orders);

/// max(p_i, floor), then normalised to sum 1. Empty in, empty out.
std::vector<double> FloorNormalise(std::vector<double> p, double floor);

/// Softmax over logits; entries equal to -infinity get probability 0. All -inf: all zero.
std::vector<double> Softmax(const std::vector<double>& logits);

/// log(sum(exp)) of a list (-inf for an empty list or all -inf).
double LogSumExp(const std::vector<double>& v);

/// MCQA: the logprob of each letter A.. (index = option position) among `top`. Tokens are
/// matched after trimming spaces and brackets ("A", " A", "(A", "A)" all count as A); several
/// variants of one letter are combined with logsumexp. Missing letters get -infinity.
std::vector<double> LetterLogprobs(const TopLogprobs& top, size_t n_options);

/// Cloze: the logprob of the option text continuing a prompt, read from the top logprobs of
/// the first position: the longest returned token that is a prefix of `continuation`
/// (e.g. " kitchen" or " living" for " living room"), compared case-insensitively with the
/// SentencePiece/BPE space marks read as spaces. Sets *matched to that token so normalised
/// (lower case; its length is the number of continuation bytes it covers), or "" if none
/// matched; the return value is then the lowest returned logprob (an upper bound).
double FirstTokenLogprob(const TopLogprobs& top, const std::string& continuation,
                         std::string* matched);

/// Calibrated cloze distribution: softmax((lp_object - lp_null) / temperature) over options.
std::vector<double> ClozeDistribution(const std::vector<double>& lp_object,
                                      const std::vector<double>& lp_null, double temperature = 1.0);

/// P("True") from the first-position top logprobs: true/false variants (case-insensitive,
/// "yes"/"no" too) are summed; returns -1 if neither appears.
double TrueProbability(const TopLogprobs& top);

}  // namespace coco::llm
