#include "sim/cpu/cost_tables.h"

namespace bunnysim {
namespace {

// Femtoseconds per unit, in WorkKind order:
//   pixel op, correlation MAC, matrix flop, memory byte, call.
// The fit (docs/processors.md, "Calibration"), in this order:
//   call    laptop 1 µs by definition of the unit; OMAP3530 fitted with the EKF rows;
//   flop    fitted, with the calls, on the EKF rows (prediction, update, add feature,
//           measurement prediction; 1st and 20th), minimising the largest relative error;
//   byte    exact on "display map" (2 ms / 10 ms) once its calls are taken off;
//   pixel   exact on "Shi–Tomasi detector" (16 ms / 122.7 ms) once its bytes and calls are off;
//   MAC     on "matching by image patch", balancing the errors at the two ends of the range.
constexpr CostTable kLaptop{"laptop", {1'157'098, 1'031'927, 345'952, 339'227, 1'000'000'000}};
constexpr CostTable kOmap3530{"omap3530",
                              {9'260'299, 16'295'227, 15'634'700, 1'696'811, 4'802'600'000}};
constexpr CostTable kPxa270 = derive_xscale_table(kOmap3530, kPxa270Scaling);
constexpr CostTable kPxa320 = derive_xscale_table(kOmap3530, kPxa320Scaling);

}  // namespace

const CostTable& laptop_cost_table() {
  return kLaptop;
}
const CostTable& omap3530_cost_table() {
  return kOmap3530;
}
const CostTable& pxa270_cost_table() {
  return kPxa270;
}
const CostTable& pxa320_cost_table() {
  return kPxa320;
}

}  // namespace bunnysim
