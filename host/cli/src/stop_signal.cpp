#include "htetro_host/stop_signal.hpp"

namespace htetro::host {

volatile sig_atomic_t g_stop_signal = 0;

namespace {

extern "C" void record_stop_signal(int sig) {
  g_stop_signal = sig;
}

}  // namespace

StopSignalScope::StopSignalScope() {
  g_stop_signal = 0;
  struct sigaction a {};
  a.sa_handler = record_stop_signal;
  sigemptyset(&a.sa_mask);
  a.sa_flags = 0;  // no SA_RESTART: a blocking poll returns at once
  ::sigaction(SIGINT, &a, &old_int_);
  ::sigaction(SIGTERM, &a, &old_term_);
}

StopSignalScope::~StopSignalScope() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

}  // namespace htetro::host
