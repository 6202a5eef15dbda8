// sim_node: a MuJoCo robot (prec_core's SimRunner) on ROS, as its own process. Parameters,
// topics and services are documented in config/sim.yaml and docs/world.md; the node itself is
// src/sim_node.cpp, shared with the prec_sim/SimNodelet nodelet.
#include <ros/ros.h>

#include <exception>

#include "../src/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh, pnh("~");
  try {
    prec::sim::SimNode node(nh, pnh, prec::sim::readSimConfig(pnh));
    ros::AsyncSpinner spinner(2);  // a blocking step service must not stall actions or timers
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("sim_node: %s", e.what());
    return 1;
  }
  return 0;
}
