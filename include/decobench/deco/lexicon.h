// The planner's lexicon: domain concepts and their seed words, read from a data file
// (assets/lexicon/lexicon.yaml), extended through WordNet to inflections (morphy) and to
// synonyms and hypernyms of the seeds (see the file's header for the rule). Lookups are cached;
// one Lexicon is shared by every planner that names the same files.
#pragma once

#include <decobench/deco/wordnet.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::deco {

// A malformed lexicon file: the message names file, line and field.
class LexiconError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the lexicon and WordNet are read from.
struct LexiconOptions {
  std::filesystem::path lexicon_file;  // empty: <kAssetDir>/lexicon/lexicon.yaml
  std::filesystem::path wordnet_dir;   // empty: kDefaultWordNetDir
};
inline constexpr const char* kDefaultWordNetDir = "/usr/share/wordnet";

// What a content word names.
struct ObjectConcept {
  std::string name;  // e.g. "block", "strawberry_jello", "dirt"
  std::string cls;   // the body class: block, jello, spam, sugar, box, grocery, broom, ...
  std::string default_destination;  // "" or a place name
  bool mass = false;                // "dirt": always every piece
  bool generic = false;             // "item", "thing": any movable object; never a WordNet target
};

// How a word was placed, for messages and tests: "seed", "inflection of <base>",
// "WordNet: <word> ~ <seed>".
struct Placement {
  std::string concept_name;
  std::string via;
  bool plural = false;  // a noun inflected to the plural
};

class Lexicon {
 public:
  // Reads the lexicon file and opens WordNet; throws LexiconError or WordNetError.
  explicit Lexicon(const LexiconOptions& options);
  // The lexicon for `options`, loaded once per (file, WordNet folder) and shared.
  static std::shared_ptr<const Lexicon> Shared(const LexiconOptions& options = {});

  // The verb concept of `word` (e.g. "move", "take", "empty"), or nullopt.
  std::optional<Placement> Verb(const std::string& word) const;
  // The object concept of `word`, or nullopt.
  std::optional<Placement> Object(const std::string& word) const;
  // The place of `word` ("table", "cupboard", ...), or nullopt.
  std::optional<Placement> Place(const std::string& word) const;
  // The drawer position of `word` ("top", "middle", "bottom"), or nullopt.
  std::optional<Placement> DrawerName(const std::string& word) const;
  // The attribute (a colour) of `word`, e.g. "red" (also "crimson" through WordNet), or nullopt.
  std::optional<Placement> Attribute(const std::string& word) const;
  // The bodies an attribute describes (assets/objects colours, as the lexicon file lists them).
  const std::vector<std::string>& BodiesWith(const std::string& attribute) const;
  // Data of an object concept named by Object().
  const ObjectConcept& ObjectNamed(const std::string& name) const;

  bool IsNounTail(const std::string& word) const;
  bool IsConnective(const std::string& word) const { return connectives_.count(word) > 0; }
  bool IsFiller(const std::string& word) const { return fillers_.count(word) > 0; }
  // "different", "separate": a drawer phrase that gives each object its own drawer.
  bool IsApartWord(const std::string& word) const { return apart_words_.count(word) > 0; }
  // True when the word is a seed or an inflection of one (no WordNet synonyms).
  bool IsListed(const std::string& word) const;

  // Up to `n` known words nearest to `word` by edit distance (ties alphabetically), among the
  // lexicon's words and `extra` (e.g. the grammar's function words).
  std::vector<std::string> Nearest(const std::string& word, const std::set<std::string>& extra,
                                   size_t n = 3) const;
  // What WordNet knows of `word` when the lexicon cannot place it, e.g. "a verb in WordNet
  // ('paint': cover with paint) with no sense leading to a domain concept"; "" when nothing.
  std::string WordNetNote(const std::string& word) const;

  const WordNet& wordnet() const { return *wordnet_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  enum class Kind { kVerb, kObject, kPlace, kDrawer, kAttribute };
  std::optional<Placement> Lookup(Kind kind, const std::string& word) const;
  std::optional<Placement> LookupUncached(Kind kind, const std::string& word) const;
  std::optional<Placement> ThroughWordNet(Kind kind, const std::string& word) const;
  const std::map<std::string, std::string>& Seeds(Kind kind) const;

  std::filesystem::path file_;
  std::unique_ptr<WordNet> wordnet_;
  int max_senses_ = 4, max_depth_ = 3;
  std::set<std::string> blocked_;
  std::map<std::string, std::string> verb_seeds_, object_seeds_, place_seeds_, drawer_seeds_,
      attribute_seeds_;
  std::map<std::string, std::vector<std::string>> attribute_bodies_;
  std::map<std::string, ObjectConcept> objects_;
  std::set<std::string> noun_tails_, connectives_, fillers_, apart_words_;
  std::set<std::string> generic_objects_;  // object concepts WordNet never leads to
  // Hypernyms (offsets) of the object seeds' first senses: a noun naming one of them ("jelly")
  // names the seed's concept.
  std::map<std::uint32_t, std::string> object_hypernyms_;
  mutable std::mutex mutex_;
  mutable std::map<std::pair<int, std::string>, std::optional<Placement>> cache_;
};

}  // namespace decobench::deco
