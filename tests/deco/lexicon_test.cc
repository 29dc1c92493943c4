// The lexicon and its WordNet reader: inflections from WordNet's exception lists and detachment
// rules, synonyms and hypernyms placed through WordNet that the lexicon file does not list,
// unknown words named with the nearest known words, bad input rejected with a typed error, and
// clear errors for a missing WordNet or lexicon file.
#include <decobench/config.h>
#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/lexicon.h>
#include <decobench/deco/symbolic_planner.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/shipped.h"

namespace decobench::deco {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const Lexicon& Lex() { return *Lexicon::Shared(); }

TEST(WordNetTest, MorphyUsesExceptionListsAndDetachmentRules) {
  const WordNet& wn = Lex().wordnet();
  // verb.exc
  EXPECT_THAT(wn.BaseForms("took", WordNetPos::kVerb), Contains("take"));
  EXPECT_THAT(wn.BaseForms("shutting", WordNetPos::kVerb), Contains("shut"));
  EXPECT_THAT(wn.BaseForms("laid", WordNetPos::kVerb), Contains("lay"));
  // detachment rules
  EXPECT_THAT(wn.BaseForms("stores", WordNetPos::kVerb), Contains("store"));
  EXPECT_THAT(wn.BaseForms("placed", WordNetPos::kVerb), Contains("place"));
  EXPECT_THAT(wn.BaseForms("sweeping", WordNetPos::kVerb), Contains("sweep"));
  EXPECT_THAT(wn.BaseForms("groceries", WordNetPos::kNoun), Contains("grocery"));
  EXPECT_THAT(wn.BaseForms("boxes", WordNetPos::kNoun), Contains("box"));
  EXPECT_THAT(wn.BaseForms("highest", WordNetPos::kAdjective), Contains("high"));
  // candidates that are no lemma are dropped
  EXPECT_TRUE(wn.BaseForms("qzxv", WordNetPos::kVerb).empty());
}

TEST(WordNetTest, IndexLookupFindsFirstLastAndMissingLemmas) {
  const WordNet& wn = Lex().wordnet();
  EXPECT_FALSE(wn.Senses("put", WordNetPos::kVerb).empty());
  EXPECT_FALSE(wn.Senses("zymosis", WordNetPos::kNoun).empty());  // near the end of index.noun
  EXPECT_FALSE(wn.Senses("'hood", WordNetPos::kNoun).empty());    // the first lemma
  EXPECT_TRUE(wn.Senses("putt3r", WordNetPos::kVerb).empty());
  const Synset& s = wn.SynsetAt(wn.Senses("tuck", WordNetPos::kVerb).front(), WordNetPos::kVerb);
  EXPECT_THAT(s.words, Contains("insert"));
}

TEST(LexiconTest, InflectionsOfSeedsComeFromWordNet) {
  for (const auto& [word, concept_name] :
       std::vector<std::pair<std::string, std::string>>{{"stores", "move"},
                                                        {"took", "take"},
                                                        {"shutting", "close"},
                                                        {"swapping", "exchange"},
                                                        {"emptied", "empty"},
                                                        {"sweeps", "sweep"}}) {
    SCOPED_TRACE(word);
    const auto p = Lex().Verb(word);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->concept_name, concept_name);
    EXPECT_THAT(p->via, StartsWith("inflection of"));
  }
  const auto g = Lex().Object("groceries");
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->concept_name, "grocery");
  EXPECT_TRUE(Lex().Object("cubes")->plural);
  EXPECT_EQ(Lex().DrawerName("highest")->concept_name, "top");
}

TEST(LexiconTest, SynonymsAndHypernymsTheFileDoesNotListArePlacedThroughWordNet) {
  const std::vector<std::tuple<std::string, std::string, bool>> cases = {
      {"stow", "move", true},                // stow -> pack
      {"tuck", "move", true},                // {tuck, insert}
      {"chuck", "move", true},               // {chuck, toss}
      {"stash", "move", true},               // {stash, lay_away}
      {"shove", "push", true},               // shove -> push
      {"tidy", "sweep", true},               // {tidy, clean_up}
      {"trade", "exchange", true},           // {trade, swap}
      {"jelly", "strawberry jello", false},  // a hypernym of jello
  };
  for (const auto& [word, concept_name, verb] : cases) {
    SCOPED_TRACE(word);
    EXPECT_FALSE(Lex().IsListed(word)) << "the test needs a word the lexicon file lacks";
    const auto p = verb ? Lex().Verb(word) : Lex().Object(word);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->concept_name, concept_name);
    EXPECT_THAT(p->via, StartsWith("WordNet"));
  }
  // Only a synset's head word counts above the word's own synset: "eat" is not "take".
  EXPECT_FALSE(Lex().Verb("eat").has_value());
  EXPECT_FALSE(Lex().Verb("paint").has_value());
}

TEST(LexiconTest, TheLexiconIsDataAWordAddedToTheFileIsUnderstood) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "decobench_lexicon";
  std::filesystem::create_directories(dir);
  std::ifstream in(std::filesystem::path(kAssetDir) / "lexicon" / "lexicon.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string anchor = "  move: [put,";
  ASSERT_NE(yaml.find(anchor), std::string::npos);
  yaml.replace(yaml.find(anchor), anchor.size(), "  move: [yeet, put,");
  const std::filesystem::path file = dir / "lexicon.yaml";
  std::ofstream(file) << yaml;
  const Lexicon custom({file, ""});
  EXPECT_FALSE(ParseInstruction("yeet the block into the top drawer", Lex()).ok);
  const InstructionParse p = ParseInstruction("yeet the block into the top drawer", custom);
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.clauses[0].verb, VerbClass::kMove);
  std::filesystem::remove_all(dir);
}

TEST(LexiconTest, UnknownWordsAreNamedWithTheNearestKnownWords) {
  InstructionParse p = ParseInstruction("put the blok in the top drawer");
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.status, PlanStatus::kUnknownWord);
  EXPECT_EQ(p.word, "blok");
  EXPECT_THAT(p.nearest, Contains("block"));
  EXPECT_THAT(p.error, HasSubstr("unknown word 'blok'"));
  EXPECT_THAT(p.error, HasSubstr("block"));
  p = ParseInstruction("flibber the block");
  EXPECT_EQ(p.status, PlanStatus::kUnknownWord);
  EXPECT_EQ(p.nearest.size(), 3u);
  // A WordNet word with no domain sense says so.
  p = ParseInstruction("paint the block");
  EXPECT_EQ(p.status, PlanStatus::kUnknownWord);
  EXPECT_THAT(p.error, HasSubstr("WordNet knows 'paint' as a verb"));
  // Through the planner: the typed status and the detail, never a plan.
  SymbolicPlanner planner;
  PlannerObservation observation;
  observation.facts.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  observation.facts.object_place = {{"block_a", "chest_top"}};
  const PlanResult r =
      planner.Plan("put the block in the middel drawer", observation, test::ShippedLibrary());
  EXPECT_EQ(r.status, PlanStatus::kUnknownWord);
  EXPECT_TRUE(r.steps.empty());
  EXPECT_THAT(r.detail, HasSubstr("middel"));
  EXPECT_THAT(r.detail, HasSubstr("middle"));
}

TEST(LexiconTest, BadInputIsATypedError) {
  auto status = [](const std::string& text) { return ParseInstruction(text).status; };
  EXPECT_EQ(status(""), PlanStatus::kInvalidInput);
  EXPECT_EQ(status("   \t\n"), PlanStatus::kInvalidInput);
  EXPECT_THAT(*InvalidInstructionText(""), HasSubstr("empty"));
  std::string long_text = "open the top drawer";
  while (long_text.size() <= kMaxInstructionChars) long_text += " and then close it";
  EXPECT_EQ(status(long_text), PlanStatus::kInvalidInput);
  EXPECT_THAT(*InvalidInstructionText(long_text), HasSubstr("at most 1000"));
  // 1000 characters of text are accepted (two-byte characters count once).
  std::string exactly(kMaxInstructionChars - 1, ' ');
  exactly[0] = 'x';
  EXPECT_FALSE(InvalidInstructionText(exactly + "\xC3\xA9").has_value());
  EXPECT_EQ(status("open the top drawer \xff\xfe"), PlanStatus::kInvalidInput);
  EXPECT_THAT(*InvalidInstructionText("open \xff"), HasSubstr("UTF-8"));
  EXPECT_THAT(*InvalidInstructionText("open \xE2\x80"), HasSubstr("UTF-8"));  // truncated
  EXPECT_EQ(status(std::string("open the\x01 top drawer")), PlanStatus::kInvalidInput);
  EXPECT_THAT(*InvalidInstructionText(std::string("open\x1b[0m")), HasSubstr("U+001B"));
  EXPECT_EQ(status(std::string("open the top drawer\0", 20)), PlanStatus::kInvalidInput);
  // Valid UTF-8 that is not English is an unknown word, not bad input.
  EXPECT_EQ(status("\xC3\xB6"
                   "ffne the top drawer"),
            PlanStatus::kUnknownWord);
  EXPECT_EQ(status("open the top drawer"), PlanStatus::kOk);
}

TEST(LexiconTest, MissingWordNetOrLexiconFilesGiveClearErrors) {
  try {
    Lexicon lexicon({"", "/nonexistent/wordnet"});
    ADD_FAILURE() << "no error";
  } catch (const WordNetError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/wordnet/index.noun"));
    EXPECT_THAT(e.what(), HasSubstr("wordnet-base"));
  }
  try {
    Lexicon lexicon({"/nonexistent/lexicon.yaml", ""});
    ADD_FAILURE() << "no error";
  } catch (const LexiconError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/lexicon.yaml"));
  }
  SymbolicPlannerOptions options;
  options.lexicon.wordnet_dir = "/nonexistent/wordnet";
  EXPECT_THROW(SymbolicPlanner{options}, WordNetError);
}

}  // namespace
}  // namespace decobench::deco
