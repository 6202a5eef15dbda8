// prec_sim/SimNodelet: the sim node inside a nodelet manager, so a policy server loaded in the
// same manager exchanges observations and actions as shared pointers (no serialisation).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "sim_node.h"

namespace prec::sim {

class SimNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      // The multi-threaded handles: a blocking step service must not stall actions or timers.
      node_ = std::make_unique<SimNode>(getMTNodeHandle(), getMTPrivateNodeHandle(),
                                        readSimConfig(getMTPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("sim_node: %s", e.what());
      throw;  // the manager refuses the load, so a launch with required="true" stops
    }
  }
  std::unique_ptr<SimNode> node_;
};

}  // namespace prec::sim

PLUGINLIB_EXPORT_CLASS(prec::sim::SimNodelet, nodelet::Nodelet)
