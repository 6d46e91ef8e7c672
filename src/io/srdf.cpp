#include "kinsweep/io/srdf.hpp"

#include <filesystem>

#include <tinyxml2.h>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

void SrdfDisabledCollisions::add_to(PairFilter& filter) const {
  for (const SrdfDisabledPair& p : pairs) filter.disabled_links.emplace_back(p.link1, p.link2);
}

SrdfDisabledCollisions read_srdf_disabled_collisions(const std::string& path,
                                                     const std::function<bool(const std::string&)>& is_known) {
  std::error_code ec;
  require(std::filesystem::is_regular_file(path, ec), path + ": SRDF file not found");
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw Error(path + ": malformed SRDF XML: " + (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  require(robot != nullptr, path + ": no <robot> element");

  SrdfDisabledCollisions out;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    const char* reason = e->Attribute("reason");
    const std::string line = " (line " + std::to_string(e->GetLineNum()) + ")";
    require(a && *a && b && *b, path + ": <disable_collisions> without link1/link2" + line);
    SrdfDisabledPair pair{a, b, reason ? reason : ""};
    if (is_known) {
      std::string unknown;
      for (const std::string* name : {&pair.link1, &pair.link2})
        if (!is_known(*name)) unknown += (unknown.empty() ? "'" : ", '") + *name + "'";
      if (!unknown.empty()) {
        out.warnings.push_back(path + line + ": <disable_collisions link1=\"" + pair.link1 + "\" link2=\"" +
                               pair.link2 + "\">: unknown link " + unknown + ", pair ignored");
        continue;
      }
    }
    out.pairs.push_back(std::move(pair));
  }
  return out;
}

SrdfDisabledCollisions read_srdf_disabled_collisions(const std::string& path, const Model& model) {
  return read_srdf_disabled_collisions(
      path, [&model](const std::string& name) { return model.find_frame(name) >= 0 || model.find_body(name) >= 0; });
}

}  // namespace kinsweep
