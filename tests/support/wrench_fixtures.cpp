#include "support/wrench_fixtures.hpp"

namespace certgrasp::test_support {

Exact rat(long p, long q) {
  Exact r{mpz_class(p), mpz_class(q)};
  r.canonicalize();
  return r;
}

Wrench<Exact> zero6() {
  Wrench<Exact> w;
  for (auto& x : w) x = 0;
  return w;
}

Points cross_polytope() {
  Points pts;
  for (int i = 0; i < 6; ++i)
    for (int s : {1, -1}) {
      Wrench<Exact> w = zero6();
      w[i] = s;
      pts.push_back(w);
    }
  return pts;
}

Points hypercube() {
  Points pts;
  for (int m = 0; m < 64; ++m) {
    Wrench<Exact> w;
    for (int i = 0; i < 6; ++i) w[i] = (m >> i & 1) ? 1 : -1;
    pts.push_back(w);
  }
  return pts;
}

Points simplex() {
  Points pts;
  for (int i = 0; i < 6; ++i) {
    Wrench<Exact> w = zero6();
    w[i] = 1;
    pts.push_back(w);
  }
  Wrench<Exact> w;
  for (auto& x : w) x = -1;
  pts.push_back(w);
  return pts;
}

Points rounded(const Points& pts) {
  Points out;
  for (const auto& p : pts) {
    Wrench<Exact> w;
    for (int i = 0; i < 6; ++i) w[i] = Exact(to_double(p[i]));
    out.push_back(w);
  }
  return out;
}

Points random_odd_denominators(std::mt19937& g, int n) {
  Points pts;
  for (int k = 0; k < n; ++k) {
    Wrench<Exact> w;
    for (auto& x : w) {
      const int q = 2 * pick(g, 1, 7) + 1;
      x = rat(pick(g, -q, q), q);
    }
    pts.push_back(w);
  }
  return pts;
}

}  // namespace certgrasp::test_support
