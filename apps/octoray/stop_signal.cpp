// SPDX-License-Identifier: BSD-3-Clause
#include "stop_signal.hpp"

#include <cstddef>
#include <unistd.h>

namespace octoray::cli {

namespace {

volatile std::sig_atomic_t received_signal = 0;
volatile std::sig_atomic_t work_to_save = 0;

/// Only async-signal-safe calls here: write(2) and _exit(2), the number formatted by hand.
void exit_with_nothing_saved(int signal_number) {
  static const char kBefore[] = "octoray: stopped by signal ";
  static const char kAfter[] = "; nothing was written\n";
  char message[sizeof kBefore + 2 + sizeof kAfter];
  std::size_t length = 0;
  for (const char* c = kBefore; *c != '\0'; ++c) message[length++] = *c;
  if (signal_number >= 10) message[length++] = static_cast<char>('0' + signal_number / 10 % 10);
  message[length++] = static_cast<char>('0' + signal_number % 10);
  for (const char* c = kAfter; *c != '\0'; ++c) message[length++] = *c;
  [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, length);
  ::_exit(128 + signal_number);
}

extern "C" void record_signal(int signal_number) {
  if (!work_to_save) exit_with_nothing_saved(signal_number);
  received_signal = signal_number;
}

}  // namespace

StopOnSignal::StopOnSignal() {
  received_signal = 0;
  work_to_save = 0;
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: a second Ctrl-C kills; SA_RESTART: reads in progress are not cut short.
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

void StopOnSignal::save_on_signal() { work_to_save = 1; }

int StopOnSignal::signal() const { return received_signal; }

}  // namespace octoray::cli
