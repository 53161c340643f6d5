// The exit status of every `htetro` command (the meanings: cli.hpp).
#pragma once

namespace htetro::host {

constexpr int kExitOk = 0;
constexpr int kExitTimeout = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitLinkError = 3;
constexpr int kExitToolFailed = 4;

}  // namespace htetro::host
