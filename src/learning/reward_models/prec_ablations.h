#pragma once
// The ablations of PREC(K) in the PREC paper's Table 2, registered as reward models and built
// with their K ("PREC-noSPR(3)"):
//   PREC-noLeaky  PREC(K) with the leak coefficient nu = 0 (hard EM); everything else PREC's.
//   PREC-noSPR    PREC(K)'s leaky EM, but the heads read an encoder of the raw (s, a) trained
//                 with them on the labels (the SPR encoder's shape, spr:), not the frozen SPR
//                 features.
//   PREC-noBoth   both changes.
// Each runs PREC(K)'s own code with its config changed; PREC-noSPR gives it the labelled
// steps' standardised (s, a) in place of the features. docs/reward-models.md ("Ablations").
#include <string>
#include <vector>

namespace prec::learning {

// The ablations' method names (without K), in the order above.
const std::vector<std::string>& precAblationNames();
// True when `method` (a name without its argument) is one of them.
bool isPrecAblation(const std::string& method);

}  // namespace prec::learning
