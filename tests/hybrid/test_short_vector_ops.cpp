// The short-vector operations installed in CVODE's vectors (hybrid/cvode/short_vector_ops.hpp)
// against SUNDIALS' own serial operations: the same bits for every coefficient case (+-1, 0,
// a == b, a == -b, general) and aliasing the library distinguishes. Bitwise equality is the
// specification here (they replace the library's arithmetic inside CVODE's step), so the checks
// compare bits, not physical quantities with tolerances.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "hybrid/cvode/cvode_handles.hpp"
#include "hybrid/cvode/short_vector_ops.hpp"

using namespace vibrocoat::hybrid;

namespace {

// A pair of vectors of one length and content: the library's serial one and the short-ops one.
struct Pair {
  cvode::NVectorHandle lib, own;
  Pair(SUNContext ctx, int n, const std::vector<double>& values)
      : lib(N_VNew_Serial(n, ctx)), own(N_VNew_Serial(n, ctx)) {
    cvode::use_short_vector_ops(own.get());
    std::memcpy(NV_DATA_S(lib.get()), values.data(), n * sizeof(double));
    std::memcpy(NV_DATA_S(own.get()), values.data(), n * sizeof(double));
  }
};

bool same_bits(const Pair& p) {
  const auto n = static_cast<size_t>(NV_LENGTH_S(p.lib.get()));
  return std::memcmp(NV_DATA_S(p.lib.get()), NV_DATA_S(p.own.get()), n * sizeof(double)) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("short-vector CVODE operations give the serial vector's bits in every special case") {
  const cvode::ContextHandle ctx = cvode::make_context();
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const std::vector<double> coefficients{1.0, -1.0, 0.0, 0.3, -0.3, 2.5, -2.5, 1e-3};
  for (int n = 1; n <= 5; ++n) {
    auto values = [&] {
      std::vector<double> v(n);
      for (double& x : v) x = u(rng);
      return v;
    };
    CAPTURE(n);
    for (double a : coefficients)
      for (double b : coefficients)
        for (int alias = 0; alias < 3; ++alias) {  // z separate, z == x, z == y
          CAPTURE(a);
          CAPTURE(b);
          CAPTURE(alias);
          Pair x(ctx.get(), n, values()), y(ctx.get(), n, values()), z(ctx.get(), n, values());
          auto target = [&](bool own) {
            Pair& p = alias == 1 ? x : alias == 2 ? y : z;
            return own ? p.own.get() : p.lib.get();
          };
          N_VLinearSum(a, x.lib.get(), b, y.lib.get(), target(false));
          N_VLinearSum(a, x.own.get(), b, y.own.get(), target(true));
          CHECK(same_bits(alias == 1 ? x : alias == 2 ? y : z));
        }
    for (double c : coefficients)
      for (bool in_place : {false, true}) {
        Pair x(ctx.get(), n, values()), z(ctx.get(), n, values());
        N_VScale(c, x.lib.get(), in_place ? x.lib.get() : z.lib.get());
        N_VScale(c, x.own.get(), in_place ? x.own.get() : z.own.get());
        CHECK(same_bits(in_place ? x : z));
        N_VAddConst(x.lib.get(), c, z.lib.get());
        N_VAddConst(x.own.get(), c, z.own.get());
        CHECK(same_bits(z));
        N_VConst(c, z.lib.get());
        N_VConst(c, z.own.get());
        CHECK(same_bits(z));
      }
    Pair x(ctx.get(), n, values()), w(ctx.get(), n, values()), z(ctx.get(), n, values());
    N_VAbs(x.lib.get(), z.lib.get());
    N_VAbs(x.own.get(), z.own.get());
    CHECK(same_bits(z));
    N_VInv(x.lib.get(), z.lib.get());
    N_VInv(x.own.get(), z.own.get());
    CHECK(same_bits(z));
    CHECK(same_bits(N_VWrmsNorm(x.lib.get(), w.lib.get()), N_VWrmsNorm(x.own.get(), w.own.get())));
    CHECK(same_bits(N_VWSqrSumLocal(x.lib.get(), w.lib.get()),
                    N_VWSqrSumLocal(x.own.get(), w.own.get())));
    // Linear combinations of 1-4 vectors, into a separate vector or into X[0] (c0 = 1 or not),
    // and scale-add-multi into separate vectors or in place: CVODE's dense output and its
    // Nordsieck updates.
    for (int count = 1; count <= 4; ++count)
      for (int into_first = 0; into_first < 3; ++into_first) {
        std::vector<Pair> X;
        for (int i = 0; i < count; ++i) X.emplace_back(ctx.get(), n, values());
        Pair target(ctx.get(), n, values());
        std::vector<double> c(count);
        for (double& ci : c) ci = u(rng);
        if (into_first == 2) c[0] = 1.0;
        std::vector<N_Vector> Xl, Xo;
        for (auto& p : X) {
          Xl.push_back(p.lib.get());
          Xo.push_back(p.own.get());
        }
        N_VLinearCombination(count, c.data(), Xl.data(), into_first ? Xl[0] : target.lib.get());
        N_VLinearCombination(count, c.data(), Xo.data(), into_first ? Xo[0] : target.own.get());
        CHECK(same_bits(into_first ? X[0] : target));
        std::vector<Pair> Y, Z;
        for (int i = 0; i < count; ++i) {
          Y.emplace_back(ctx.get(), n, values());
          Z.emplace_back(ctx.get(), n, values());
        }
        std::vector<N_Vector> Yl, Yo, Zl, Zo;
        for (int i = 0; i < count; ++i) {
          Yl.push_back(Y[i].lib.get());
          Yo.push_back(Y[i].own.get());
          Zl.push_back(Z[i].lib.get());
          Zo.push_back(Z[i].own.get());
        }
        const bool in_place = into_first != 0;
        N_VScaleAddMulti(count, c.data(), X[0].lib.get(), Yl.data(), in_place ? Yl.data() : Zl.data());
        N_VScaleAddMulti(count, c.data(), X[0].own.get(), Yo.data(), in_place ? Yo.data() : Zo.data());
        for (int i = 0; i < count; ++i) CHECK(same_bits(in_place ? Y[i] : Z[i]));
      }
  }
}
