#pragma once
// The leaky EM's ELBO log as JSON, one object per record (run files and checkpoints).
#include <vector>

#include <nlohmann/json.hpp>

#include "learning/leaky_em.h"

namespace prec::learning {

inline nlohmann::ordered_json elboLogJson(const std::vector<ElboRecord>& log) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const ElboRecord& r : log)
    out.push_back({{"iteration", r.iteration},
                   {"phase", r.phase},
                   {"elbo", r.elbo},
                   {"non_empty", r.non_empty},
                   {"reassigned", r.reassigned},
                   {"loss", r.loss}});
  return out;
}

}  // namespace prec::learning
