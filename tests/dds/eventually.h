#pragma once
// Waits for something a DDS thread makes true: polls `pred` every 10 ms
// until it holds or `patience` runs out, and returns its last value.

#include <chrono>
#include <thread>

template <class Pred>
bool eventually(Pred pred, std::chrono::seconds patience = std::chrono::seconds(20)) {
  const auto end = std::chrono::steady_clock::now() + patience;
  while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return pred();
}
