// Backend types for TEST_CASE_TEMPLATE: every backend must pass the same physical checks.
#pragma once
#include "hybrid/analytic_backend.hpp"
#include "hybrid/cvode/cvode_backend.hpp"

namespace vibrocoat::test {

struct TightCvode : hybrid::CvodeBackend {
  TightCvode() : hybrid::CvodeBackend(hybrid::CvodeOptions{1e-12, 1e-14, hybrid::CvodeMethod::Adams, 100000}) {}
};
struct TightCvodeBdf : hybrid::CvodeBackend {
  TightCvodeBdf() : hybrid::CvodeBackend(hybrid::CvodeOptions{1e-12, 1e-14, hybrid::CvodeMethod::BDF, 100000}) {}
};
struct Analytic : hybrid::AnalyticBackend {
  Analytic() : hybrid::AnalyticBackend(hybrid::CvodeOptions{1e-12, 1e-14, hybrid::CvodeMethod::Adams, 100000}) {}
};

}  // namespace vibrocoat::test
