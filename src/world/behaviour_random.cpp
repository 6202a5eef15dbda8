#include "world/behaviour_random.h"

#include "world/planner_task.h"

namespace prec::world {

RandomBehaviour::RandomBehaviour(const Env& env) {
  ctrlRange(env.model(), &lo_, &hi_);
}

Eigen::VectorXd RandomBehaviour::act(Env&) {
  Eigen::VectorXd a(lo_.size());
  for (std::size_t j = 0; j < lo_.size(); ++j)
    a[j] = std::uniform_real_distribution<double>(lo_[j], hi_[j])(rng_);
  return a;
}

}  // namespace prec::world
