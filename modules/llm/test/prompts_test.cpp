#include <gtest/gtest.h>

#include "coco/llm/prompts.h"

namespace coco::llm {
namespace {

TEST(Prompts, McqaMatchesThePaperExample) {
  // Sec. III-A, verbatim.
  EXPECT_EQ(McqaPrompt("toaster", {"kitchen", "bathroom", "livingroom", "garage"}),
            "Predict the location of a toaster.\n(A) Kitchen\n(B) Bathroom\n(C) Livingroom\n"
            "(D) Garage\nReturn the letter that represents the location:");
}

TEST(Prompts, SurfaceOptionsAndArticles) {
  EXPECT_EQ(McqaPrompt("apple", {"counter in kitchen", "coffee_table in living_room"}),
            "Predict the location of an apple.\n(A) Counter in kitchen\n"
            "(B) Coffee table in living room\nReturn the letter that represents the location:");
  EXPECT_EQ(WithArticle("action_figure"), "an action figure");
  EXPECT_EQ(WithArticle("toaster"), "a toaster");
  EXPECT_EQ(OptionLetter(25), "Z");
  EXPECT_THROW(OptionLetter(26), std::invalid_argument);
  std::string s, r;
  ASSERT_TRUE(SplitSurfaceOption("coffee table in living room", &s, &r));
  EXPECT_EQ(s, "coffee table");
  EXPECT_EQ(r, "living room");
  EXPECT_FALSE(SplitSurfaceOption("counter", &s, &r));
}

TEST(Prompts, AppendixPrompts) {
  EXPECT_EQ(DescriptionPrompt("toaster"),
            "Explain the common use of a toaster in three sentences.");
  EXPECT_EQ(ToggleUserPrompt("light_switch"), "The following is the object: light switch");
  EXPECT_NE(ToggleSystemPrompt().find("such as doorknobs and light switches."), std::string::npos);
  EXPECT_NE(LgbuSystemPrompt().find("co_detected: other objects found at the same location."),
            std::string::npos);
}

TEST(Prompts, LgbuUserPromptFromContext) {
  const LgbuContext c = ParseLgbuContext(
      R"({"belief": {"kitchen": 0.6, "pantry_room": 0.4}, "observation_location": "kitchen",
          "visibility": 0.75, "result": false, "co_detected": ["bowl", "cup"]})");
  EXPECT_EQ(c.belief_text, "kitchen: 0.60, pantry room: 0.40");
  EXPECT_EQ(LgbuUserPrompt("apple", c, {"kitchen", "pantry_room"}),
            "- Current belief about apple: kitchen: 0.60, pantry room: 0.40\n"
            "- observation_location: kitchen\n- visibility: 0.75\n- result: not found\n"
            "- co_detected: bowl, cup\nGiven this information, where is apple most likely to be?\n"
            "(A) Kitchen\n(B) Pantry room\nReturn the letter that represents the location:");
}

TEST(Prompts, LgbuContextErrorsNameTheField) {
  try {
    ParseLgbuContext(
        R"({"belief": "x", "observation_location": "k", "visibility": 2, "result": true})");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("context.visibility"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseLgbuContext("{"), std::invalid_argument);
  try {
    ParseLgbuContext(R"({"belief": "x", "visibility": 0.5, "result": true})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observation_location"), std::string::npos);
  }
}

TEST(Prompts, ClozeTemplate) {
  EXPECT_EQ(FillTemplate("In a house, {a_object} is usually found in the", "toaster", ""),
            "In a house, a toaster is usually found in the");
  EXPECT_EQ(FillTemplate("In {a_room}, {a_object} is usually found on the", "apple", "living_room"),
            "In a living room, an apple is usually found on the");
}

}  // namespace
}  // namespace coco::llm
