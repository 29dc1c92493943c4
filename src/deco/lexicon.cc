// The lexicon: seed words from the data file, inflections and synonyms through WordNet.
#include <decobench/config.h>
#include <decobench/deco/lexicon.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <deque>
#include <limits>

namespace decobench::deco {
namespace {

// Particles of phrasal verbs: "lay_away" in a synset names the seed "lay".
const std::set<std::string>& Particles() {
  static const std::set<std::string> words = {"away", "aside", "down", "in",   "into",
                                              "up",   "off",   "out",  "back", "over"};
  return words;
}

WordNetPos PosOf(int kind) {
  return kind == 0 ? WordNetPos::kVerb : kind >= 3 ? WordNetPos::kAdjective : WordNetPos::kNoun;
}

std::vector<std::string> Words(const std::filesystem::path& file, const YAML::Node& node,
                               const std::string& field) {
  if (!node.IsSequence()) {
    throw LexiconError(fmt::format("{}:{}: {} must be a list of words", file.string(),
                                   node.Mark().line + 1, field));
  }
  std::vector<std::string> out;
  for (const YAML::Node& w : node) out.push_back(w.as<std::string>());
  return out;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

Lexicon::Lexicon(const LexiconOptions& options) {
  file_ = options.lexicon_file.empty()
              ? std::filesystem::path(kAssetDir) / "lexicon" / "lexicon.yaml"
              : options.lexicon_file;
  wordnet_ = std::make_unique<WordNet>(options.wordnet_dir.empty()
                                           ? std::filesystem::path(kDefaultWordNetDir)
                                           : options.wordnet_dir);
  YAML::Node root;
  try {
    root = YAML::LoadFile(file_.string());
  } catch (const YAML::BadFile&) {
    throw LexiconError(
        fmt::format("lexicon file {} cannot be read (set the planner's "
                    "lexicon_file, default assets/lexicon/lexicon.yaml)",
                    file_.string()));
  } catch (const YAML::Exception& e) {
    throw LexiconError(fmt::format("{}: {}", file_.string(), e.what()));
  }
  auto need = [&](const char* key) {
    const YAML::Node n = root[key];
    if (!n) throw LexiconError(fmt::format("{}: missing section '{}'", file_.string(), key));
    return n;
  };
  auto add_seed = [&](std::map<std::string, std::string>& seeds, const std::string& word,
                      const std::string& concept_name, const YAML::Node& at) {
    auto [it, inserted] = seeds.emplace(word, concept_name);
    if (!inserted && it->second != concept_name) {
      throw LexiconError(fmt::format("{}:{}: '{}' is a seed of both {} and {}", file_.string(),
                                     at.Mark().line + 1, word, it->second, concept_name));
    }
  };
  if (const YAML::Node wn = root["wordnet"]) {
    if (wn["max_senses"]) max_senses_ = wn["max_senses"].as<int>();
    if (wn["max_depth"]) max_depth_ = wn["max_depth"].as<int>();
    if (wn["blocked"]) {
      for (const std::string& w : Words(file_, wn["blocked"], "wordnet.blocked"))
        blocked_.insert(w);
    }
  }
  for (const auto& kv : need("verbs")) {
    const std::string concept_name = kv.first.as<std::string>();
    for (const std::string& w : Words(file_, kv.second, "verbs." + concept_name))
      add_seed(verb_seeds_, w, concept_name, kv.second);
  }
  for (const auto& kv : need("objects")) {
    ObjectConcept c;
    c.name = kv.first.as<std::string>();
    const YAML::Node& n = kv.second;
    if (!n["class"] || !n["seeds"]) {
      throw LexiconError(fmt::format("{}:{}: objects.{} needs 'class' and 'seeds'", file_.string(),
                                     n.Mark().line + 1, c.name));
    }
    c.cls = n["class"].as<std::string>();
    if (n["default_destination"])
      c.default_destination = n["default_destination"].as<std::string>();
    c.mass = n["plural"] && n["plural"].as<bool>();
    c.generic = n["generic"] && n["generic"].as<bool>();
    if (c.generic) generic_objects_.insert(c.name);
    for (const std::string& w : Words(file_, n["seeds"], "objects." + c.name + ".seeds"))
      add_seed(object_seeds_, w, c.name, n);
    objects_[c.name] = c;
  }
  for (const auto& kv : need("places")) {
    const std::string place = kv.first.as<std::string>();
    for (const std::string& w : Words(file_, kv.second, "places." + place))
      add_seed(place_seeds_, w, place, kv.second);
  }
  for (const auto& kv : need("drawer_names")) {
    const std::string drawer = kv.first.as<std::string>();
    for (const std::string& w : Words(file_, kv.second, "drawer_names." + drawer))
      add_seed(drawer_seeds_, w, drawer, kv.second);
  }
  if (const YAML::Node attributes = root["attributes"]) {
    for (const auto& kv : attributes) {
      const std::string name = kv.first.as<std::string>();
      const YAML::Node& n = kv.second;
      if (!n["seeds"] || !n["bodies"]) {
        throw LexiconError(fmt::format("{}:{}: attributes.{} needs 'seeds' and 'bodies'",
                                       file_.string(), n.Mark().line + 1, name));
      }
      for (const std::string& w : Words(file_, n["seeds"], "attributes." + name + ".seeds"))
        add_seed(attribute_seeds_, w, name, n);
      attribute_bodies_[name] = Words(file_, n["bodies"], "attributes." + name + ".bodies");
    }
  }
  for (const std::string& w : Words(file_, need("noun_tails"), "noun_tails")) noun_tails_.insert(w);
  for (const std::string& w : Words(file_, need("connectives"), "connectives"))
    connectives_.insert(w);
  for (const std::string& w : Words(file_, need("fillers"), "fillers")) fillers_.insert(w);
  if (root["apart_words"]) {
    for (const std::string& w : Words(file_, root["apart_words"], "apart_words"))
      apart_words_.insert(w);
  }

  // Hypernyms of every object seed's first two senses, two steps up: "jelly" names the jello.
  for (const auto& [seed, concept_name] : object_seeds_) {
    if (generic_objects_.count(concept_name)) continue;
    const std::vector<std::uint32_t> senses = wordnet_->Senses(seed, WordNetPos::kNoun);
    for (size_t i = 0; i < senses.size() && i < 2; ++i) {
      std::vector<std::uint32_t> frontier = {senses[i]};
      for (int depth = 0; depth < 2; ++depth) {
        std::vector<std::uint32_t> next;
        for (std::uint32_t s : frontier) {
          for (std::uint32_t h : wordnet_->SynsetAt(s, WordNetPos::kNoun).hypernyms) {
            auto [it, inserted] = object_hypernyms_.emplace(h, concept_name);
            if (!inserted && it->second != concept_name) it->second = "";  // shared: no concept
            next.push_back(h);
          }
        }
        frontier = std::move(next);
      }
    }
  }
}

std::shared_ptr<const Lexicon> Lexicon::Shared(const LexiconOptions& options) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, std::shared_ptr<const Lexicon>> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = loaded[{options.lexicon_file.string(), options.wordnet_dir.string()}];
  if (!slot) slot = std::make_shared<const Lexicon>(options);
  return slot;
}

const std::map<std::string, std::string>& Lexicon::Seeds(Kind kind) const {
  switch (kind) {
    case Kind::kVerb:
      return verb_seeds_;
    case Kind::kObject:
      return object_seeds_;
    case Kind::kPlace:
      return place_seeds_;
    case Kind::kDrawer:
      return drawer_seeds_;
    case Kind::kAttribute:
      return attribute_seeds_;
  }
  return verb_seeds_;
}

std::optional<Placement> Lexicon::Verb(const std::string& word) const {
  return Lookup(Kind::kVerb, word);
}
std::optional<Placement> Lexicon::Object(const std::string& word) const {
  return Lookup(Kind::kObject, word);
}
std::optional<Placement> Lexicon::Place(const std::string& word) const {
  return Lookup(Kind::kPlace, word);
}
std::optional<Placement> Lexicon::DrawerName(const std::string& word) const {
  return Lookup(Kind::kDrawer, word);
}

std::optional<Placement> Lexicon::Attribute(const std::string& word) const {
  return Lookup(Kind::kAttribute, word);
}

const std::vector<std::string>& Lexicon::BodiesWith(const std::string& attribute) const {
  return attribute_bodies_.at(attribute);
}

const ObjectConcept& Lexicon::ObjectNamed(const std::string& name) const {
  return objects_.at(name);
}

bool Lexicon::IsNounTail(const std::string& word) const { return noun_tails_.count(word) > 0; }

std::optional<Placement> Lexicon::Lookup(Kind kind, const std::string& word) const {
  const std::pair<int, std::string> key{static_cast<int>(kind), word};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  std::optional<Placement> found = LookupUncached(kind, word);
  std::lock_guard<std::mutex> lock(mutex_);
  cache_[key] = found;
  return found;
}

std::optional<Placement> Lexicon::LookupUncached(Kind kind, const std::string& word) const {
  const auto& seeds = Seeds(kind);
  if (auto it = seeds.find(word); it != seeds.end()) {
    // A seed listed beside its own singular ("groceries" next to "grocery") is a plural.
    bool plural = false;
    if (kind == Kind::kObject) {
      for (const std::string& base : wordnet_->BaseForms(word, PosOf(static_cast<int>(kind)))) {
        auto singular = seeds.find(base);
        plural =
            plural || (base != word && singular != seeds.end() && singular->second == it->second);
      }
    }
    return Placement{it->second, "seed", plural};
  }
  for (const std::string& base : wordnet_->BaseForms(word, PosOf(static_cast<int>(kind)))) {
    if (base == word) continue;
    if (auto it = seeds.find(base); it != seeds.end()) {
      return Placement{it->second, "inflection of " + base, kind == Kind::kObject};
    }
  }
  // Drawer names are a closed class: WordNet's adjective synonyms lead astray ("blue" shares a
  // synset with "low").
  if (kind == Kind::kDrawer) return std::nullopt;
  return ThroughWordNet(kind, word);
}

bool Lexicon::IsListed(const std::string& word) const {
  for (Kind kind : {Kind::kVerb, Kind::kObject, Kind::kPlace, Kind::kDrawer, Kind::kAttribute}) {
    const auto& seeds = Seeds(kind);
    if (seeds.count(word)) return true;
    for (const std::string& base : wordnet_->BaseForms(word, PosOf(static_cast<int>(kind)))) {
      if (seeds.count(base)) return true;
    }
  }
  return false;
}

std::optional<Placement> Lexicon::ThroughWordNet(Kind kind, const std::string& word) const {
  const WordNetPos pos = PosOf(static_cast<int>(kind));
  const auto& seeds = Seeds(kind);
  struct Best {
    int score = std::numeric_limits<int>::max();
    std::string concept_name, seed;
    bool ambiguous = false;
  } best;
  auto offer = [&](int score, const std::string& concept_name, const std::string& seed) {
    if (concept_name.empty()) return;
    if (kind == Kind::kObject && generic_objects_.count(concept_name)) return;
    if (score < best.score) {
      best = {score, concept_name, seed, false};
    } else if (score == best.score && concept_name != best.concept_name) {
      best.ambiguous = true;
    }
  };
  // The seed a synset word names: the word itself, or the head of a phrasal verb.
  auto seed_of = [&](const std::string& w) -> std::string {
    if (seeds.count(w)) return w;
    const size_t underscore = w.find('_');
    if (kind == Kind::kVerb && underscore != std::string::npos &&
        w.find('_', underscore + 1) == std::string::npos &&
        Particles().count(w.substr(underscore + 1)) && seeds.count(w.substr(0, underscore))) {
      return w.substr(0, underscore);
    }
    return "";
  };
  const std::vector<std::string> bases = wordnet_->BaseForms(word, pos);
  for (const std::string& base : bases) {
    if (blocked_.count(base)) return std::nullopt;
  }
  for (const std::string& base : bases) {
    const std::vector<std::uint32_t> senses = wordnet_->Senses(base, pos);
    for (int i = 0; i < static_cast<int>(senses.size()) && i < max_senses_; ++i) {
      // Breadth-first up the hypernyms (adjectives: similar-to) from sense i.
      std::deque<std::pair<std::uint32_t, int>> queue = {{senses[i], 0}};
      std::set<std::uint32_t> seen = {senses[i]};
      while (!queue.empty()) {
        const auto [offset, depth] = queue.front();
        queue.pop_front();
        const Synset& s = wordnet_->SynsetAt(offset, pos);
        // At depth 0 any synonym counts; further up only the synset's head word, so that a
        // general synset ("consume, ingest, take in, take") does not make "eat" a take.
        for (size_t k = 0; k < s.words.size(); ++k) {
          if (depth > 0 && k > 0) break;
          const std::string seed = seed_of(s.words[k]);
          if (!seed.empty()) offer(i + depth, seeds.at(seed), seed);
        }
        if (kind == Kind::kObject && depth == 0) {
          if (auto it = object_hypernyms_.find(offset); it != object_hypernyms_.end())
            offer(i + 2, it->second, it->second);
        }
        const bool adjective = kind == Kind::kDrawer || kind == Kind::kAttribute;
        const int limit = adjective ? 1 : max_depth_;
        if (depth >= limit) continue;
        for (std::uint32_t next : adjective ? s.similar : s.hypernyms) {
          if (seen.insert(next).second) queue.push_back({next, depth + 1});
        }
      }
    }
  }
  if (best.concept_name.empty() || best.ambiguous) return std::nullopt;
  return Placement{best.concept_name, fmt::format("WordNet: {} ~ {}", word, best.seed),
                   kind == Kind::kObject && !bases.empty() && bases.front() != word};
}

std::vector<std::string> Lexicon::Nearest(const std::string& word,
                                          const std::set<std::string>& extra, size_t n) const {
  std::set<std::string> vocabulary = extra;
  for (Kind kind : {Kind::kVerb, Kind::kObject, Kind::kPlace, Kind::kDrawer, Kind::kAttribute}) {
    for (const auto& [w, c] : Seeds(kind)) vocabulary.insert(w);
  }
  vocabulary.insert(connectives_.begin(), connectives_.end());
  vocabulary.insert(fillers_.begin(), fillers_.end());
  vocabulary.insert(apart_words_.begin(), apart_words_.end());
  std::vector<std::pair<size_t, std::string>> scored;
  for (const std::string& v : vocabulary) {
    if (v == word || v.find(' ') != std::string::npos) continue;
    scored.push_back({EditDistance(word, v), v});
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < n; ++i) out.push_back(scored[i].second);
  return out;
}

std::string Lexicon::WordNetNote(const std::string& word) const {
  std::vector<std::string> kinds;
  if (!wordnet_->BaseForms(word, WordNetPos::kVerb).empty()) kinds.push_back("a verb");
  if (!wordnet_->BaseForms(word, WordNetPos::kNoun).empty()) kinds.push_back("a noun");
  if (!wordnet_->BaseForms(word, WordNetPos::kAdjective).empty()) kinds.push_back("an adjective");
  if (kinds.empty()) return "";
  std::string what = kinds[0];
  for (size_t i = 1; i < kinds.size(); ++i)
    what += (i + 1 == kinds.size() ? " and " : ", ") + kinds[i];
  return fmt::format(
      "WordNet knows '{}' as {}, but none of its first {} senses leads to a concept "
      "of the lexicon within {} hypernym steps",
      word, what, max_senses_, max_depth_);
}

}  // namespace decobench::deco
