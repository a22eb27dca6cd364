#include "coco/llm/prompts.h"

#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace coco::llm {

std::string Humanize(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (c == '_') c = ' ';
  return s;
}

std::string WithArticle(const std::string& name) {
  const std::string h = Humanize(name);
  if (h.empty()) return h;
  const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(h[0])));
  const bool vowel = c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u';
  return (vowel ? "an " : "a ") + h;
}

std::string OptionLetter(size_t index) {
  if (index >= 26) throw std::invalid_argument("MCQA supports at most 26 options (A-Z)");
  return std::string(1, static_cast<char>('A' + index));
}

namespace {
std::string Capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}
std::string OptionsText(const std::vector<std::string>& options) {
  std::string out;
  for (size_t i = 0; i < options.size(); ++i)
    out += "(" + OptionLetter(i) + ") " + Capitalised(Humanize(options[i])) + "\n";
  return out;
}
}  // namespace

std::string McqaPrompt(const std::string& object, const std::vector<std::string>& options) {
  return "Predict the location of " + WithArticle(object) + ".\n" + OptionsText(options) +
         "Return the letter that represents the location:";
}

std::string DescriptionPrompt(const std::string& object) {
  return "Explain the common use of " + WithArticle(object) + " in three sentences.";
}

std::string ToggleSystemPrompt() {
  return "You will be given an object that commonly appears in a typical household "
         "environment. Using common sense, determine if the object tends to be distributed "
         "throughout a typical household, such as doorknobs and light switches.";
}

std::string ToggleUserPrompt(const std::string& object) {
  return "The following is the object: " + Humanize(object);
}

std::string LgbuSystemPrompt() {
  return "You will receive:\n"
         "- Current belief about where an object might be located.\n"
         "- observation_location: the location that was just inspected.\n"
         "- visibility: how much of the location was visible. 0 means not visible at all, 1 "
         "means fully visible.\n"
         "- result: whether the object was found there.\n"
         "- co_detected: other objects found at the same location.\n"
         "Based on this information and common sense, predict where the object is most likely "
         "to be now. Choose the most likely location from the given options.";
}

LgbuContext ParseLgbuContext(const std::string& json_text) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(json_text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("field 'context': not JSON: ") + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument("field 'context': not a JSON object");
  LgbuContext c;
  auto need = [&](const char* f) -> const json& {
    if (!j.contains(f))
      throw std::invalid_argument(std::string("field 'context.") + f + "' missing");
    return j[f];
  };
  const json& b = need("belief");
  if (b.is_string()) {
    c.belief_text = b.get<std::string>();
  } else if (b.is_object()) {
    for (auto it = b.begin(); it != b.end(); ++it) {
      if (!it.value().is_number())
        throw std::invalid_argument("field 'context.belief." + it.key() + "': not a number");
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.2f", it.value().get<double>());
      if (!c.belief_text.empty()) c.belief_text += ", ";
      c.belief_text += Humanize(it.key()) + ": " + buf;
    }
  } else {
    throw std::invalid_argument("field 'context.belief': expected an object or a string");
  }
  const json& loc = need("observation_location");
  if (!loc.is_string())
    throw std::invalid_argument("field 'context.observation_location': not a string");
  c.observation_location = Humanize(loc.get<std::string>());
  const json& vis = need("visibility");
  if (!vis.is_number() || vis.get<double>() < 0 || vis.get<double>() > 1)
    throw std::invalid_argument("field 'context.visibility': expected a number in [0,1]");
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", vis.get<double>());
  c.visibility = buf;
  const json& res = need("result");
  if (res.is_boolean())
    c.result = res.get<bool>() ? "found" : "not found";
  else if (res.is_string())
    c.result = res.get<std::string>();
  else
    throw std::invalid_argument("field 'context.result': expected a boolean or a string");
  c.co_detected_text = "none";
  if (j.contains("co_detected")) {
    const json& cd = j["co_detected"];
    if (cd.is_string()) {
      c.co_detected_text = cd.get<std::string>();
    } else if (cd.is_array()) {
      std::string t;
      for (const json& o : cd) {
        if (!o.is_string())
          throw std::invalid_argument("field 'context.co_detected[]': not a string");
        if (!t.empty()) t += ", ";
        t += Humanize(o.get<std::string>());
      }
      if (!t.empty()) c.co_detected_text = t;
    } else {
      throw std::invalid_argument("field 'context.co_detected': expected a list or a string");
    }
  }
  return c;
}

std::string LgbuUserPrompt(const std::string& object, const LgbuContext& ctx,
                           const std::vector<std::string>& options) {
  const std::string name = Humanize(object);
  return "- Current belief about " + name + ": " + ctx.belief_text + "\n" +
         "- observation_location: " + ctx.observation_location + "\n" +
         "- visibility: " + ctx.visibility + "\n" + "- result: " + ctx.result + "\n" +
         "- co_detected: " + ctx.co_detected_text + "\n" + "Given this information, where is " +
         name + " most likely to be?\n" + OptionsText(options) +
         "Return the letter that represents the location:";
}

std::string LgbuClozePrefix(const std::string& object, const LgbuContext& ctx, bool surfaces) {
  const std::string name = Humanize(object);
  return LgbuSystemPrompt() + "\n\n- Current belief about " + name + ": " + ctx.belief_text + "\n" +
         "- observation_location: " + ctx.observation_location + "\n" +
         "- visibility: " + ctx.visibility + "\n" + "- result: " + ctx.result + "\n" +
         "- co_detected: " + ctx.co_detected_text + "\n" + "Given this information, the " + name +
         " is most likely " + (surfaces ? "on the" : "in the");
}

std::string FillTemplate(std::string tmpl, const std::string& object, const std::string& room) {
  auto replace = [&](const std::string& key, const std::string& value) {
    for (size_t p = tmpl.find(key); p != std::string::npos; p = tmpl.find(key, p + value.size()))
      tmpl.replace(p, key.size(), value);
  };
  replace("{a_object}", WithArticle(object));
  replace("{object}", Humanize(object));
  replace("{a_room}", WithArticle(room));
  replace("{room}", Humanize(room));
  return tmpl;
}

bool SplitSurfaceOption(const std::string& option, std::string* surface, std::string* room) {
  const std::string sep = " in ";
  const size_t p = option.rfind(sep);
  if (p == std::string::npos || p == 0 || p + sep.size() >= option.size()) return false;
  *surface = option.substr(0, p);
  *room = option.substr(p + sep.size());
  return true;
}

}  // namespace coco::llm
