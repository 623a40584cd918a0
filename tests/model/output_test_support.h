// Shared by the output-layout tests: the paper case's output dimensions and the check of a
// channel id's one-line error.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "base/errors.h"
#include "model/output_layout.h"

namespace wt::test_support {

// The paper case: 301 rail nodes over 16.3 m, 31 sleepers on 3 ballast layers, its four masses,
// and the nonlinear support elements `nonlinear` (none: the paper's linear track).
inline OutputDimensions PaperDimensions(std::vector<SupportElementKey> nonlinear = {}) {
  OutputDimensions d;
  d.rail_nodes = 301;
  d.rail_length = 16.3;
  d.sleepers = 31;
  d.ballast_layers = 3;
  d.masses = {"contact_mass", "wheelset", "bogie", "car_body"};
  d.nonlinear_supports = std::move(nonlinear);
  return d;
}

// The one-line error naming the id, with `reason_part` in it.
inline void ExpectChannelError(const std::string& id, const OutputDimensions& d,
                               const std::string& reason_part) {
  try {
    ResolveChannel(id, d);
    ADD_FAILURE() << id << " was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), id);
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

}  // namespace wt::test_support
