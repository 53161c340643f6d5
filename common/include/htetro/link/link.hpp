// The host <-> firmware serial link protocol, everything in one include.
// docs/protocol.md is the specification; the headers are:
//   crc16.hpp          CRC-16/CCITT-FALSE
//   frame_limits.hpp   frame sizes
//   frame_encoder.hpp  payload -> COBS frame
//   frame_decoder.hpp  bytes -> payloads, byte at a time
//   protocol.hpp       version, types, error codes, modes, fault bits, sizes
//   commands.hpp       host -> firmware messages
//   replies.hpp        HelloReply, Ack, Nack, ParamValue
//   telemetry.hpp      per-tick telemetry
//   parse.hpp          parse_command / parse_reply dispatch
//   sequence.hpp       sequence-number window
//   param_table.hpp    parameter ids, names, units, ranges, defaults
//   param_binding.hpp  parameters <-> htetro::RobotParams
//   send.hpp           message -> wire bytes in one call
#pragma once

#include "htetro/link/crc16.hpp"
#include "htetro/link/frame_decoder.hpp"
#include "htetro/link/frame_encoder.hpp"
#include "htetro/link/frame_limits.hpp"
#include "htetro/link/param_binding.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro/link/parse.hpp"
#include "htetro/link/protocol.hpp"
#include "htetro/link/send.hpp"
#include "htetro/link/sequence.hpp"
#include "htetro/link/telemetry.hpp"
