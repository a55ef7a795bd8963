// `spart bench` built without Pinocchio (-DSPART_BENCH_PINOCCHIO=OFF, the default).
#include "pinocchio_side.hpp"

namespace spart::bench {

const char* pinocchio_counterpart(const std::string&) { return ""; }
void add_pinocchio_cases(std::vector<Case>&, const CaseInfo&, const ModelXd&, const State&, std::vector<std::string>&) {}
bool pinocchio_available() { return false; }
std::string pinocchio_version() { return ""; }

}  // namespace spart::bench
