#include "firmware/console/line_editor.h"

namespace hakobu::console {

namespace {
constexpr std::uint8_t kIacByte = 255, kSb = 250, kSe = 240, kWill = 251, kDont = 254;
}

void LineEditor::reset() {
  len_ = 0;
  line_len_ = 0;
  buf_[0] = '\0';
  state_ = kData;
  overflow_ = false;
  after_cr_ = false;
}

LineEditor::Result LineEditor::endLine() {
  const bool too_long = overflow_;
  overflow_ = false;
  if (too_long) len_ = 0;
  buf_[len_] = '\0';
  line_len_ = len_;
  const Result r = too_long ? kTooLong : kLine;
  // The line stays readable until the next byte arrives.
  len_ = 0;
  return r;
}

LineEditor::Result LineEditor::feed(std::uint8_t b) {
  switch (state_) {
    case kIac:
      if (b >= kWill && b <= kDont) state_ = kIacOption;
      else if (b == kSb) state_ = kSub;
      else state_ = kData;   // IAC IAC (a literal 255) and two-byte commands: ignored
      return kNone;
    case kIacOption:
      state_ = kData;
      return kNone;
    case kSub:
      if (b == kIacByte) state_ = kSubIac;
      return kNone;
    case kSubIac:
      state_ = (b == kSe) ? kData : kSub;
      return kNone;
    case kData:
      break;
  }
  const bool after_cr = after_cr_;
  after_cr_ = false;
  if (b == kIacByte) {
    state_ = kIac;
    return kNone;
  }
  if (b == '\r') {
    after_cr_ = true;
    return endLine();
  }
  if (b == '\n' || b == '\0') {
    if (after_cr) return kNone;        // second half of CR LF / CR NUL
    if (b == '\0') return kNone;
    return endLine();
  }
  if (b == 0x08 || b == 0x7f) {
    if (!overflow_ && len_ > 0) --len_;
    return kNone;
  }
  if (b == '\t') b = ' ';
  if (b < 0x20) return kNone;
  if (len_ >= kMaxLine) {
    overflow_ = true;
    return kNone;
  }
  if (!overflow_) buf_[len_++] = static_cast<char>(b);
  return kNone;
}

}  // namespace hakobu::console
