#pragma once
// The paper's sample problem as a test fixture, for tests that link the
// planner: its site, and a request with a deterministic iteration budget.

#include <gtest/gtest.h>

#include <memory>

#include "planner/plan_request.h"
#include "test_util.h"

namespace dzbrief::testing {

class PaperSample : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
    in_ = PlanRequest::forSite(*site_);
    in_.settings.iterations = 3000;
  }
  std::unique_ptr<Site> site_;
  PlanRequest in_;
};

}  // namespace dzbrief::testing
