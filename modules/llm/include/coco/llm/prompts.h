// The paper's prompts (Sec. III-A, Appendices A-C) and the cloze prefixes, as pure functions.
#pragma once

#include <string>
#include <vector>

namespace coco::llm {

/// "action_figure" -> "action figure" (Housekeep and layout names are snake_case).
std::string Humanize(const std::string& name);
/// "a toaster", "an apple" (from the humanized name).
std::string WithArticle(const std::string& name);
/// "A", "B", ... for index 0, 1, ...; throws std::invalid_argument past 'Z'.
std::string OptionLetter(size_t index);

/// Sec. III-A:
///   Predict the location of a toaster.
///   (A) Kitchen
///   ...
///   Return the letter that represents the location:
std::string McqaPrompt(const std::string& object, const std::vector<std::string>& options);

/// Appendix A: "Explain the common use of a toaster in three sentences."
std::string DescriptionPrompt(const std::string& object);

/// Appendix B.
std::string ToggleSystemPrompt();
std::string ToggleUserPrompt(const std::string& object);

/// Appendix C. The options text is the lettered list as in McqaPrompt.
std::string LgbuSystemPrompt();
struct LgbuContext {
  std::string belief_text;           ///< e.g. "kitchen: 0.60, pantry room: 0.40"
  std::string observation_location;  ///< the location just inspected
  std::string visibility;            ///< "0.75"
  std::string result;                ///< "found" / "not found"
  std::string co_detected_text;      ///< "bowl, cup" or "none"
};
/// Parses the context JSON of llm_request_t: {"belief": {opt: p} | "text",
/// "observation_location": str, "visibility": number, "result": bool | str,
/// "co_detected": [str] | str}. Throws std::invalid_argument naming the field.
LgbuContext ParseLgbuContext(const std::string& json_text);
std::string LgbuUserPrompt(const std::string& object, const LgbuContext& ctx,
                           const std::vector<std::string>& options);
/// The cloze form of Appendix C: system prompt, the context lines, then "Given this
/// information, the apple is most likely in the" (rooms) / "... on the" (surfaces), which
/// each option's name continues.
std::string LgbuClozePrefix(const std::string& object, const LgbuContext& ctx, bool surfaces);

/// Fills a cloze template: {object}, {a_object}, {room}, {a_room} are replaced.
std::string FillTemplate(std::string tmpl, const std::string& object, const std::string& room);

/// Splits a surface option written "surface in room" into its parts; returns false if the
/// text has no " in ".
bool SplitSurfaceOption(const std::string& option, std::string* surface, std::string* room);

}  // namespace coco::llm
