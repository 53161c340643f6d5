// A firmware-shaped use of the link, compiled for the ATmega2560 to measure
// its flash and static RAM: bytes in -> frame decoder -> parse_command ->
// ACK/NACK out, plus one telemetry frame a tick. Not run, only sized.
#include "htetro/link/frame_decoder.hpp"
#include "htetro/link/parse.hpp"
#include "htetro/link/send.hpp"
#include "htetro/link/sequence.hpp"

static htetro::link::FrameDecoder g_decoder;
static htetro::link::SeqTracker g_seq;
static uint8_t g_tx[htetro::link::kMaxWireFrame];
volatile uint8_t g_rx_byte;
volatile uint8_t g_sink;

static void send(size_t n) {
  for (size_t i = 0; i < n; ++i) g_sink = g_tx[i];
}

int main() {
  namespace hl = htetro::link;
  hl::Telemetry t{};
  for (;;) {
    if (g_decoder.feed(g_rx_byte) == hl::FrameStatus::Frame) {
      hl::Command c;
      hl::ParseResult r = hl::parse_command(g_decoder.payload(), g_decoder.payload_size(), &c);
      if (r.ok() && c.type == hl::MsgType::Hello) {
        g_seq.reset(r.seq);
      } else if (r.ok()) {
        r.error = g_seq.check(r.seq);
        if (r.ok()) g_seq.consume(r.seq);
      }
      if (r.ok()) {
        send(hl::encode_message_frame(hl::Ack{r.seq, r.type}, g_tx, sizeof g_tx));
        t.last_seq = r.seq;
      } else {
        send(hl::encode_message_frame(hl::make_nack(r), g_tx, sizeof g_tx));
      }
    }
    t.time_us += 20000;
    send(hl::encode_message_frame(t, g_tx, sizeof g_tx));
  }
}
