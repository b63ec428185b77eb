#pragma once
// MPFR numbers for the certified directed roundings (docs/design.md sections 2, 5, 7). MPFR rounds
// every operation correctly in the requested direction, so a result rounded towards +inf
// (MPFR_RNDU) is a proven upper bound of the real result and one rounded towards -inf
// (MPFR_RNDD) a proven lower bound; chaining operations whose directions agree keeps the bound.

#include <gmp.h>
#include <mpfr.h>

#include "certgrasp/arithmetic.hpp"

namespace certgrasp::internal {

/// An MPFR number of fixed precision (bits), owned.
class MpfrNumber {
 public:
  explicit MpfrNumber(mpfr_prec_t precision) { mpfr_init2(v_, precision); }
  ~MpfrNumber() { mpfr_clear(v_); }
  MpfrNumber(const MpfrNumber&) = delete;
  MpfrNumber& operator=(const MpfrNumber&) = delete;

  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }
  /// The exact rational value (a finite MPFR number is a dyadic rational).
  Exact exact() const {
    Exact q;
    mpfr_get_q(q.get_mpq_t(), v_);
    return q;
  }

 private:
  mpfr_t v_;
};

}  // namespace certgrasp::internal
