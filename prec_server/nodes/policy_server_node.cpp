// policy_server_node: the policy server as its own process. Parameters, topics and services
// are documented in config/policy_server.yaml; the server itself is src/policy_server.cpp,
// shared with the prec_server/PolicyServerNodelet nodelet.
#include <prec_ros/param_config.h>
#include <ros/ros.h>

#include <exception>

#include "../src/policy_server.h"
#include "deploy/policy_server_config.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy_server");
  ros::NodeHandle nh, pnh("~");
  try {
    const prec::Config params = prec::ros_params::privateConfig(pnh);
    prec::server::PolicyServer server(nh, pnh, prec::deploy::policyServerConfigFrom(params.root()));
    // Two threads: a bundle being verified and loaded must not stall the actions.
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("policy_server: %s", e.what());
    return 1;
  }
  return 0;
}
