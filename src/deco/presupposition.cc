#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/presupposition.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/skill_model.h>

#include <algorithm>
#include <set>

namespace decobench::deco {
namespace {

// Whether body `body` is one of the things `noun` (a parser noun) names.
bool NounFits(const std::string& noun, const std::string& body) {
  if (noun == "block") return IsBlock(body);
  if (noun == "strawberry jello") return IsJelloBox(body);
  if (noun == "box") return IsJelloBox(body) || IsGrocery(body);
  if (noun == "broom") return IsBroom(body);
  if (noun == "rubbish") return IsRubbish(body);
  if (noun == "thing") return true;  // "the item": any object
  return noun == body;               // spam, sugar
}

// The noun and its attribute: "the blue block" fits the blue block only.
bool PhraseFits(const EntityPhrase& phrase, const std::string& body) {
  if (!NounFits(phrase.noun, body)) return false;
  return phrase.attribute.empty() ||
         std::find(phrase.attribute_bodies.begin(), phrase.attribute_bodies.end(), body) !=
             phrase.attribute_bodies.end();
}

// The places a location phrase names; "it" is the drawer mentioned last.
std::vector<std::string> PlacesOf(const EntityPhrase& location, const std::string& last_drawer) {
  std::vector<std::string> places;
  switch (location.kind) {
    case EntityPhrase::Kind::kDrawer:
      for (const std::string& drawer : location.drawers) places.push_back(DrawerPlace(drawer));
      break;
    case EntityPhrase::Kind::kPlace:
      places.push_back(location.place == "chest" ? kPlaceChestTop : location.place);
      break;
    case EntityPhrase::Kind::kIt:
      if (!last_drawer.empty()) places.push_back(last_drawer);
      break;
    default:
      break;
  }
  return places;
}

// How many objects a phrase asks for; 0 means every candidate.
int CountOf(const EntityPhrase& phrase) {
  using Q = EntityPhrase::Quantity;
  if (phrase.quantity == Q::kCount) return phrase.count;
  if (phrase.quantity == Q::kAll) return phrase.count;
  return phrase.plural ? 0 : 1;
}

}  // namespace

std::map<std::string, std::string> PresupposedPlaces(const std::string& instruction,
                                                     const std::vector<std::string>& seen,
                                                     const std::vector<std::string>& unseen,
                                                     const std::vector<std::string>& hiding,
                                                     std::set<std::string>* undetermined) {
  std::map<std::string, std::string> result;
  const InstructionParse parse = ParseInstruction(instruction);
  if (!parse.ok) return result;
  std::vector<std::string> remaining = unseen;
  std::vector<std::string> visible = seen;  // seen objects not referred to yet
  std::set<std::string> mentioned;          // nouns named so far
  std::string last_drawer;                  // place of the drawer mentioned last
  for (const ClauseParse& clause : parse.clauses) {
    const bool has_destination = std::any_of(
        clause.relations.begin(), clause.relations.end(),
        [](const RelationPhrase& r) { return r.role == RelationPhrase::Role::kDestination; });
    const bool taking = clause.verb == VerbClass::kTake || clause.verb == VerbClass::kPull;
    // Source relations of the clause, each with the number of objects before it.
    std::vector<std::pair<int, std::vector<std::string>>> sources;
    for (const RelationPhrase& relation : clause.relations) {
      const bool source = relation.role == RelationPhrase::Role::kSource ||
                          (relation.role == RelationPhrase::Role::kAmbiguous &&
                           relation.after_object > 0 && (has_destination || taking));
      if (!source) continue;
      std::vector<std::string> places = PlacesOf(relation.location, last_drawer);
      if (!places.empty()) sources.push_back({relation.after_object, std::move(places)});
    }
    // "take the red and the blue block out of the middle and top drawers respectively": the k-th
    // object phrase comes from the k-th place named.
    std::vector<std::string> respective;
    if (clause.respectively) {
      for (const auto& [after, places] : sources) {
        respective.insert(respective.end(), places.begin(), places.end());
      }
      const auto phrases = std::count_if(
          clause.objects.begin(), clause.objects.end(),
          [](const EntityPhrase& p) { return p.kind == EntityPhrase::Kind::kObject; });
      if (static_cast<size_t>(phrases) != respective.size()) respective.clear();
    }
    size_t object_phrase = 0;
    for (size_t i = 0; i < clause.objects.size(); ++i) {
      const EntityPhrase& phrase = clause.objects[i];
      if (phrase.kind != EntityPhrase::Kind::kObject) continue;
      // The source right after this object, else the clause's first, else the last drawer.
      std::vector<std::string> where;
      for (const auto& [after, places] : sources) {
        if (after == static_cast<int>(i) + 1) where = places;
      }
      if (!respective.empty()) where = {respective[object_phrase]};
      ++object_phrase;
      // "the block" again is the block named before, unless it comes from somewhere of its own
      // ("the block out of the top drawer and the block out of the bottom drawer").
      const bool again = phrase.quantity == EntityPhrase::Quantity::kDefinite && !phrase.plural &&
                         mentioned.count(phrase.noun) && where.empty();
      mentioned.insert(phrase.noun);
      if (again) continue;
      // Visible objects of the noun are what the phrase refers to first ("the blocks" with
      // blocks in view are those).
      const int wanted = CountOf(phrase);
      int count = wanted;
      bool any_visible = false;
      // An object said to come from a place no camera sees into (a closed drawer) is not one
      // of the visible ones.
      const bool from_hidden =
          !where.empty() && std::all_of(where.begin(), where.end(), [&](const std::string& w) {
            return std::find(hiding.begin(), hiding.end(), w) != hiding.end();
          });
      for (auto it = from_hidden ? visible.end() : visible.begin(); it != visible.end();) {
        if (!PhraseFits(phrase, *it)) {
          ++it;
          continue;
        }
        any_visible = true;
        it = visible.erase(it);
        if (wanted > 0 && --count == 0) break;
      }
      if (wanted > 0 ? count == 0 : any_visible) continue;
      if (where.empty() && !sources.empty()) where = sources.front().second;
      if (where.empty() && !last_drawer.empty()) where = {last_drawer};
      if (where.empty() && hiding.size() == 1) where = hiding;
      if (where.empty()) continue;
      if (undetermined != nullptr && count > 0) {
        const auto fits = std::count_if(remaining.begin(), remaining.end(),
                                        [&](const auto& o) { return PhraseFits(phrase, o); });
        if (fits > count) {
          for (const std::string& o : remaining) {
            if (PhraseFits(phrase, o)) undetermined->insert(o);
          }
        }
      }
      int assigned = 0;
      for (auto it = remaining.begin();
           it != remaining.end() && (count == 0 || assigned < count);) {
        if (!PhraseFits(phrase, *it)) {
          ++it;
          continue;
        }
        result[*it] = where[std::min<size_t>(assigned, where.size() - 1)];
        ++assigned;
        it = remaining.erase(it);
      }
    }
    // "empty the middle drawer" presupposes something in it: with nothing seen there (it is a
    // closed drawer no camera sees into), the first unseen object a drawer holds (a block, then
    // the jello) is taken to be inside.
    if (clause.verb == VerbClass::kEmpty) {
      for (const EntityPhrase& phrase : clause.objects) {
        std::vector<std::string> places;
        if (phrase.kind == EntityPhrase::Kind::kDrawer) {
          for (const std::string& d : phrase.drawers) places.push_back(DrawerPlace(d));
          if (phrase.drawers.empty() && !last_drawer.empty()) places.push_back(last_drawer);
        } else if (phrase.kind == EntityPhrase::Kind::kIt && !last_drawer.empty()) {
          places.push_back(last_drawer);
        }
        for (const std::string& place : places) {
          if (std::find(hiding.begin(), hiding.end(), place) == hiding.end()) continue;
          if (std::any_of(result.begin(), result.end(),
                          [&](const auto& r) { return r.second == place; }))
            continue;
          for (auto fits : {IsBlock, IsJelloBox}) {
            auto it = std::find_if(remaining.begin(), remaining.end(), fits);
            if (it == remaining.end()) continue;
            result[*it] = place;
            remaining.erase(it);
            break;
          }
        }
      }
    }
    // Sweeping needs a broom: one nobody sees is in the one place that could hide it.
    if (clause.verb == VerbClass::kSweep && hiding.size() == 1 &&
        std::none_of(seen.begin(), seen.end(), IsBroom) &&
        std::none_of(result.begin(), result.end(),
                     [](const auto& r) { return IsBroom(r.first); })) {
      auto broom = std::find_if(remaining.begin(), remaining.end(), IsBroom);
      if (broom != remaining.end()) {
        result[*broom] = hiding.front();
        remaining.erase(broom);
      }
    }
    // Drawers this clause mentions become "the drawer" / "it" of the next ones.
    for (const EntityPhrase& phrase : clause.objects) {
      if (phrase.kind == EntityPhrase::Kind::kDrawer && phrase.drawers.size() == 1)
        last_drawer = DrawerPlace(phrase.drawers.front());
    }
    for (const RelationPhrase& relation : clause.relations) {
      if (relation.location.kind == EntityPhrase::Kind::kDrawer &&
          relation.location.drawers.size() == 1)
        last_drawer = DrawerPlace(relation.location.drawers.front());
    }
  }
  return result;
}

}  // namespace decobench::deco
