#include "bench.hpp"

#include "budget.hpp"

namespace htetro::avrsim {

int run_bench(const Options& opt, std::ostream& out, std::ostream& err) {
  AvrSim sim(opt);
  std::string e;
  if (!sim.load(&e)) {
    err << "htetro-avr-sim: " << e << "\n";
    return 1;
  }
  sim.run_for_us(5000000);
  BenchExtra x;
  x.shape = std::string(1, htetro::shape_letter(opt.shape));
  out << budget_json(sim, x) << std::endl;
  return 0;
}

}  // namespace htetro::avrsim
