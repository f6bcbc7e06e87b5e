#pragma once
// FeedbackLoop: plant G(s) and controller K(s) of the DIDF loop, with e = r - y, v = K[e],
// u = v + d - c. Validation happens on construction; a value type afterwards.
//
//   open loop        G_n = K G
//   nominal poles    roots of den_G den_K + num_G num_K
//   P(s)             transfer from the cancelling signal c to e: with r = d = 0,
//                    e = -G u = -G (K e - c)  =>  P = G / (1 + G K). Likewise d -> e is -P.

#include <complex>
#include <vector>

#include "engine/models/state_space.hpp"
#include "engine/models/transfer_function.hpp"

namespace ctrlsweep::disturbance {

class FeedbackLoop {
 public:
  // Throws InputError unless both are proper with finite coefficients and the plant is
  // strictly proper (a biproper plant with a biproper controller is an algebraic loop).
  FeedbackLoop(TransferFunction plant, TransferFunction controller);

  const TransferFunction& plant() const { return plant_; }
  const TransferFunction& controller() const { return controller_; }
  TransferFunction open_loop() const { return controller_ * plant_; }
  TransferFunction cancellation_path() const;  // P = G / (1 + G K)
  Polynomial nominal_characteristic() const;
  std::vector<std::complex<double>> nominal_poles() const;
  bool nominal_stable() const;

 private:
  TransferFunction plant_, controller_;
};

}  // namespace ctrlsweep::disturbance
