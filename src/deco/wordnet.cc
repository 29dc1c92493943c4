// WordNet reader (see wordnet.h). File formats: wndb(5WN); morphology: morphy(7WN).
#include <decobench/deco/wordnet.h>
#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <unordered_map>

namespace decobench::deco {

struct WordNet::PosFiles {
  std::ifstream index, data;
  std::uint64_t index_size = 0;
  std::unordered_map<std::string, std::vector<std::string>> exceptions;  // inflected → bases
  std::unordered_map<std::string, std::vector<std::uint32_t>> senses;    // cache
  std::unordered_map<std::uint32_t, Synset> synsets;                     // cache
};

namespace {

const char* PosName(WordNetPos pos) {
  switch (pos) {
    case WordNetPos::kNoun:
      return "noun";
    case WordNetPos::kVerb:
      return "verb";
    case WordNetPos::kAdjective:
      return "adj";
  }
  return "?";
}

char PosChar(WordNetPos pos) {
  return pos == WordNetPos::kNoun ? 'n' : pos == WordNetPos::kVerb ? 'v' : 'a';
}

// morphy's detachment rules (suffix → replacement) per part of speech.
const std::vector<std::pair<std::string, std::string>>& Rules(WordNetPos pos) {
  static const std::vector<std::pair<std::string, std::string>> noun = {
      {"s", ""},      {"ses", "s"},   {"xes", "x"},   {"zes", "z"},
      {"ches", "ch"}, {"shes", "sh"}, {"men", "man"}, {"ies", "y"}};
  static const std::vector<std::pair<std::string, std::string>> verb = {
      {"s", ""},   {"ies", "y"}, {"es", "e"},  {"es", ""},
      {"ed", "e"}, {"ed", ""},   {"ing", "e"}, {"ing", ""}};
  static const std::vector<std::pair<std::string, std::string>> adj = {
      {"er", ""}, {"est", ""}, {"er", "e"}, {"est", "e"}};
  return pos == WordNetPos::kNoun ? noun : pos == WordNetPos::kVerb ? verb : adj;
}

std::ifstream Open(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw WordNetError(fmt::format(
        "WordNet file {} is missing: install Debian's wordnet-base (scripts/setup.sh) or point "
        "the planner's wordnet_dir at a WordNet 3.0 dict folder",
        path.string()));
  }
  return in;
}

}  // namespace

WordNet::WordNet(const std::filesystem::path& dir) : dir_(dir) {
  for (WordNetPos pos : {WordNetPos::kNoun, WordNetPos::kVerb, WordNetPos::kAdjective}) {
    auto files = std::make_unique<PosFiles>();
    files->index = Open(dir / fmt::format("index.{}", PosName(pos)));
    files->data = Open(dir / fmt::format("data.{}", PosName(pos)));
    files->index.seekg(0, std::ios::end);
    files->index_size = static_cast<std::uint64_t>(files->index.tellg());
    std::ifstream exc = Open(dir / fmt::format("{}.exc", PosName(pos)));
    std::string line;
    while (std::getline(exc, line)) {
      std::istringstream words(line);
      std::string inflected, base;
      words >> inflected;
      while (words >> base) files->exceptions[inflected].push_back(base);
    }
    files_[static_cast<int>(pos)] = std::move(files);
  }
}

WordNet::~WordNet() = default;

WordNet::PosFiles& WordNet::Files(WordNetPos pos) const { return *files_[static_cast<int>(pos)]; }

std::vector<std::uint32_t> WordNet::Senses(const std::string& lemma, WordNetPos pos) const {
  std::lock_guard<std::mutex> lock(mutex_);
  PosFiles& f = Files(pos);
  if (auto it = f.senses.find(lemma); it != f.senses.end()) return it->second;
  std::vector<std::uint32_t> out;
  // Binary search over byte positions: LineFrom(p) is the first line starting at or after p, so
  // its key does not decrease with p. Index lines are sorted by lemma (byte order); the license
  // lines at the top start with spaces (key "") and sort first.
  std::string line;
  auto line_from = [&](std::uint64_t at) -> bool {
    f.index.clear();
    f.index.seekg(static_cast<std::streamoff>(at > 0 ? at - 1 : 0));
    if (at > 0) std::getline(f.index, line);  // up to the newline at or after at - 1
    return static_cast<bool>(std::getline(f.index, line));
  };
  auto key_of = [](const std::string& l) { return l.substr(0, l.find(' ')); };
  std::uint64_t lo = 0, hi = f.index_size;
  while (lo < hi) {
    const std::uint64_t mid = lo + (hi - lo) / 2;
    if (line_from(mid) && key_of(line) < lemma) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (line_from(lo) && key_of(line) == lemma) {
    std::istringstream words(line);
    std::string w, p;
    int synset_cnt = 0, p_cnt = 0, sense_cnt = 0, tagsense = 0;
    words >> w >> p >> synset_cnt >> p_cnt;
    for (int i = 0; i < p_cnt; ++i) words >> w;
    words >> sense_cnt >> tagsense;
    std::uint32_t offset = 0;
    while (words >> offset) out.push_back(offset);
  }
  f.senses[lemma] = out;
  return out;
}

const Synset& WordNet::SynsetAt(std::uint32_t offset, WordNetPos pos) const {
  std::lock_guard<std::mutex> lock(mutex_);
  PosFiles& f = Files(pos);
  if (auto it = f.synsets.find(offset); it != f.synsets.end()) return it->second;
  f.data.clear();
  f.data.seekg(offset);
  std::string line;
  if (!std::getline(f.data, line)) {
    throw WordNetError(fmt::format("{}: no synset at offset {}",
                                   (dir_ / fmt::format("data.{}", PosName(pos))).string(), offset));
  }
  Synset s;
  s.offset = offset;
  std::istringstream in(line.substr(0, line.find('|')));
  std::uint32_t read_offset = 0;
  std::string lex_filenum, ss_type, w_cnt_hex;
  in >> read_offset >> lex_filenum >> ss_type >> w_cnt_hex;
  if (read_offset != offset) {
    throw WordNetError(fmt::format("{}: offset {} does not start a synset",
                                   (dir_ / fmt::format("data.{}", PosName(pos))).string(), offset));
  }
  const int w_cnt = std::stoi(w_cnt_hex, nullptr, 16);
  for (int i = 0; i < w_cnt; ++i) {
    std::string word, lex_id;
    in >> word >> lex_id;
    word = word.substr(0, word.find('('));  // adjective markers such as "(a)"
    std::transform(word.begin(), word.end(), word.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    s.words.push_back(word);
  }
  int p_cnt = 0;
  in >> p_cnt;
  for (int i = 0; i < p_cnt; ++i) {
    std::string symbol, target_pos, source_target;
    std::uint32_t target = 0;
    in >> symbol >> target >> target_pos >> source_target;
    if ((symbol == "@" || symbol == "@i") && target_pos[0] == PosChar(pos))
      s.hypernyms.push_back(target);
    if (symbol == "&") s.similar.push_back(target);
  }
  return f.synsets.emplace(offset, std::move(s)).first->second;
}

std::vector<std::string> WordNet::BaseForms(const std::string& word, WordNetPos pos) const {
  std::vector<std::string> out;
  auto add = [&](const std::string& base) {
    if (std::find(out.begin(), out.end(), base) == out.end() && IsLemma(base, pos))
      out.push_back(base);
  };
  add(word);
  {
    std::vector<std::string> bases;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const PosFiles& f = Files(pos);
      if (auto it = f.exceptions.find(word); it != f.exceptions.end()) bases = it->second;
    }
    for (const std::string& b : bases) add(b);
  }
  for (const auto& [suffix, replacement] : Rules(pos)) {
    if (word.size() > suffix.size() &&
        word.compare(word.size() - suffix.size(), suffix.size(), suffix) == 0) {
      add(word.substr(0, word.size() - suffix.size()) + replacement);
    }
  }
  return out;
}

}  // namespace decobench::deco
