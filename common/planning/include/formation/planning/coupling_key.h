#pragma once
// Which of a UAV's couplings: the neighbour and the kind.

#include "formation/planning/messages.h"

namespace formation::planning {

// One coupling of this UAV with a neighbour.
struct CouplingKey {
  int other = 0;
  CouplingKind kind = CouplingKind::kCollision;
  bool operator<(const CouplingKey& o) const {
    return other != o.other ? other < o.other : static_cast<int>(kind) < static_cast<int>(o.kind);
  }
};

}  // namespace formation::planning
