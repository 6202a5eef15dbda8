#pragma once
// The robot environments: one MuJoCo model plus its observation, reward and health rules
// (docs/robots.md). Each robot lives in world/robots/<name>/; this header is the contract used
// by the pool generators, the sim node and the evaluation rollouts.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

struct mjModel_;
struct mjData_;

namespace prec::world {

struct StepResult {
  Eigen::VectorXd obs;
  double reward = 0;
  bool terminated = false;  // the robot's health rule failed
  bool truncated = false;   // the 1000-step limit was reached
};

// Full simulator state for planning rollouts: restore(snapshot()) is bit-exact.
struct Snapshot {
  double time = 0;
  int step_count = 0;
  std::vector<double> qpos, qvel, act, ctrl, qacc_warmstart;
};

class Env {
 public:
  virtual ~Env() = default;

  virtual const std::string& name() const = 0;  // a name of robots::robotNames()
  virtual int obsDim() const = 0;
  virtual int actDim() const = 0;
  virtual double dt() const = 0;  // timestep * frame_skip
  virtual int maxSteps() const { return 1000; }

  // Seeded reset noise as the robot's spec sets it; returns the first observation.
  virtual Eigen::VectorXd reset(std::uint64_t seed) = 0;
  // Throws prec::Error for a wrong-size or non-finite action. Actions are clipped to ctrlrange.
  virtual StepResult step(const Eigen::VectorXd& action) = 0;
  virtual Eigen::VectorXd observation() const = 0;

  virtual Snapshot snapshot() const = 0;
  virtual void restore(const Snapshot& s) = 0;

  // Raw access for the sim node (tf, markers) and benchmarks.
  virtual const mjModel_* model() const = 0;
  virtual mjData_* data() = 0;
  virtual double xPosition() const = 0;  // torso x, for velocity-based cost terms
};

// The registered robot of that name (robots::robotNames() lists them); throws
// robots::unknownRobot(name) when there is none.
std::unique_ptr<Env> makeEnv(const std::string& name);

}  // namespace prec::world
