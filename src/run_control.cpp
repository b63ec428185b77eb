#include "certgrasp/run_control.hpp"

#include "certgrasp/errors.hpp"

namespace certgrasp {

void RunControl::check() const {
  if (token && token->stop_requested()) throw Cancelled();
}

}  // namespace certgrasp
