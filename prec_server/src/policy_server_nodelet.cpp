// prec_server/PolicyServerNodelet: the policy server inside a nodelet manager, so with the sim
// nodelet in the same manager observations and actions pass as shared pointers.
#include <nodelet/nodelet.h>
#include <prec_ros/param_config.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "deploy/policy_server_config.h"
#include "policy_server.h"

namespace prec::server {

class PolicyServerNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      const Config params = ros_params::privateConfig(getPrivateNodeHandle());
      // Multi-threaded handles: loading a received bundle must not stall the actions.
      server_ = std::make_unique<PolicyServer>(getMTNodeHandle(), getMTPrivateNodeHandle(),
                                               deploy::policyServerConfigFrom(params.root()));
    } catch (const std::exception& e) {
      NODELET_FATAL("policy_server: %s", e.what());
      throw;  // the manager refuses the load, so a launch with required="true" stops
    }
  }
  std::unique_ptr<PolicyServer> server_;
};

}  // namespace prec::server

PLUGINLIB_EXPORT_CLASS(prec::server::PolicyServerNodelet, nodelet::Nodelet)
