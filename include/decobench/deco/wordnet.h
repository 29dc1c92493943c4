// A reader of the WordNet 3.0 database as Debian's wordnet-base installs it
// (/usr/share/wordnet: index.<pos>, data.<pos>, <pos>.exc). It reads only what a lookup needs:
// the exception lists (small) at construction, then index lines by binary search over the sorted
// index file and synsets by their byte offset in the data file, each cached.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace decobench::deco {

// The WordNet folder is missing or lacks a file; the message names the path and the package.
class WordNetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class WordNetPos { kNoun, kVerb, kAdjective };

// One synset: its words (lowercase, multi-word lemmas with '_') and hypernym offsets.
struct Synset {
  std::uint32_t offset = 0;
  std::vector<std::string> words;
  std::vector<std::uint32_t> hypernyms;  // '@' and '@i' pointers (same part of speech)
  std::vector<std::uint32_t> similar;    // '&' pointers (adjectives)
};

class WordNet {
 public:
  // Opens the database under `dir`; throws WordNetError naming the missing file.
  explicit WordNet(const std::filesystem::path& dir);
  ~WordNet();

  // Base forms of `word` (lowercase) as morphy finds them: the exception list, then the
  // detachment rules of `pos`, keeping candidates WordNet has as lemmas; the word itself first
  // when it is a lemma. Empty when none.
  std::vector<std::string> BaseForms(const std::string& word, WordNetPos pos) const;
  // Synset offsets of lemma `lemma` in sense order (most frequent first); empty when none.
  std::vector<std::uint32_t> Senses(const std::string& lemma, WordNetPos pos) const;
  // The synset at `offset` in data.<pos>; throws WordNetError on a bad offset.
  const Synset& SynsetAt(std::uint32_t offset, WordNetPos pos) const;
  // True when `lemma` is a WordNet lemma of `pos`.
  bool IsLemma(const std::string& lemma, WordNetPos pos) const {
    return !Senses(lemma, pos).empty();
  }

  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct PosFiles;
  PosFiles& Files(WordNetPos pos) const;

  std::filesystem::path dir_;
  std::unique_ptr<PosFiles> files_[3];
  mutable std::mutex mutex_;
};

}  // namespace decobench::deco
