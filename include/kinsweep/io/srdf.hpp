// MoveIt SRDF: the <disable_collisions> pairs, which become PairFilter::disabled.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "kinsweep/tree/model.hpp"

namespace kinsweep {

struct SrdfDisabledPair {
  std::string link1;
  std::string link2;
  std::string reason;  ///< e.g. "Adjacent", "Never", "Default"; may be empty
};

struct SrdfDisabledCollisions {
  /// Pairs whose links are both known (all pairs when no `is_known` was given).
  std::vector<SrdfDisabledPair> pairs;
  /// One line per pair dropped because a link is unknown, naming file and link.
  std::vector<std::string> warnings;

  /// Appends the pairs to filter.disabled_links: they disable the links' own collision
  /// bodies, not bodies added to the links' frames.
  void add_to(PairFilter& filter) const;
};

/// Reads every <disable_collisions link1="..." link2="..." reason="..."/> of the SRDF
/// at `path`, in file order. A pair naming a link for which `is_known` is false is
/// dropped with a warning, not an error (SRDFs often cover several robot variants).
/// Throws Error naming the file for a missing file, malformed XML, no <robot>
/// element, or a <disable_collisions> without link1/link2.
SrdfDisabledCollisions read_srdf_disabled_collisions(const std::string& path,
                                                     const std::function<bool(const std::string&)>& is_known = {});

/// As above, with the frames and bodies of `model` as the known names (a
/// ModelBuilder's peek() works too).
SrdfDisabledCollisions read_srdf_disabled_collisions(const std::string& path, const Model& model);

}  // namespace kinsweep
