// A program built against the installed HAMMER package: the Core
// (hammer::hammer) and the skeleton library (hammer::skeleton).
#include <hammer/hammer.hpp>
#include <hammer/skeleton/skeleton.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace HAMMER;
  Core::Ptr core = Core::make();
  core->registerPair(SimpleInverseModel::make("hold", StringVector{"x"},
                                              [](const State::KPtr& current, const State::KPtr&) {
                                                Signals::Ptr s = Signals::make();
                                                s->put<double>("x", current->get<double>("x"));
                                                return s;
                                              }),
                     SimpleForwardModel::make("hold", [](const Signals::KPtr& s) {
                       State::Ptr p = State::make();
                       p->put<double>("x", s->get<double>("x"));
                       return p;
                     }));
  core->setConfidenceFunction([](const std::string&, const State&, const State&) { return 1.0; });
  for (int t = 0; t < 3; ++t) {
    State::Ptr s = State::make();
    s->put<double>("x", 1.0);
    core->step(s);
  }
  // Functions compiled into the skeleton library, not inline in its headers.
  skeleton::Joint elbow{};
  const bool found = skeleton::jointFromName("left_elbow", elbow) && elbow == skeleton::Joint::LeftElbow;
  const double rightAngle = skeleton::angleBetween({1, 0, 0}, {0, 1, 0});
  std::cout << "hammer " << versionString() << ": confidence " << core->confidence("hold") << ", joint "
            << (found ? skeleton::jointName(elbow) : "?") << ", angle " << rightAngle << "\n";
  const bool ok = core->confidence("hold") == 2.0 && found && std::abs(rightAngle - std::acos(0.0)) < 1e-12;
  return ok ? 0 : 1;
}
