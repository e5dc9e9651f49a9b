#include "core/ledger.hpp"

namespace pancake {

double EnergyLedger::relative_error() const {
  if (!(flowed > 0.0)) return 0.0;
  return imbalance() / flowed;
}

}  // namespace pancake
