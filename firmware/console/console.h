// The debug console's command language: one implementation, served over TCP
// on the robot (ANT, hal/openr) and on the host (hal/host/tcp_console).
//
// A session is one connection.  Each line is one command; its reply is any
// number of data lines followed by exactly one line that starts with "ok" or
// "error: ".  A command with an error changes nothing.  Pilot events arrive
// asynchronously as "event: ..." lines on every session.
//
// Units in the language: distances in mm, angles in degrees, times in s.
//
//   goto front|back|left|right     approach a side of the box (needs a model)
//   goto X Y [THETA]               object-centric goal (mm mm deg)
//   push ANGLE DIST                push along ANGLE (object-centric, deg) DIST mm
//   pushto X Y THETA               push the box to a world pose (mm mm deg)
//   look | stop | model | status | seg | get [NAME] | set NAME VALUE
//   log start [FILE] | log stop | auth TOKEN | help [CMD] | quit
//
// Commands that move the robot (look, goto, push, pushto) need `auth TOKEN`
// on the session first when a token is configured; `stop` never does.
// No heap: sessions, lines and replies live in fixed buffers.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/console/line_editor.h"
#include "firmware/console/transport.h"
#include "firmware/msg/LineSet.h"
#include "firmware/msg/PilotEvent.h"
#include "firmware/msg/PilotRequest.h"
#include "firmware/msg/TargetModel.h"
#include "hal/object.h"

namespace hakobu::console {

constexpr std::size_t kMaxSessions = 4;       // simultaneous clients
constexpr std::size_t kMaxTokens = 8;         // words in one command line
constexpr std::size_t kMaxAuthToken = 32;     // bytes of the configured token
constexpr std::size_t kMaxWatched = 8;        // objects listed by `status`
constexpr std::size_t kMaxAuthFailures = 3;   // wrong tokens before hang-up
constexpr std::size_t kReplyBytes = 320;      // one reply line, formatted

// Where Pilot requests go (the console object's Request subject).
class RequestSink {
 public:
  virtual ~RequestSink() = default;
  virtual bool send(const msg::PilotRequest& r) = 0;   // false: refused or not connected
};

// Recording, offered by the runtime (a log writer on the stick or a host file).
class LogControl {
 public:
  virtual ~LogControl() = default;
  // path: where to record, or nullptr for the runtime's default.  On failure
  // writes a one-line reason into error (capacity cap) and returns false.
  virtual bool start(const char* path, char* error, std::size_t cap) = 0;
  virtual bool stop(char* error, std::size_t cap) = 0;
  virtual bool active() const = 0;
  virtual const char* path() const = 0;   // of the running recording
};

// A value `get`/`set` can reach; it fills the matching PilotRequest field.
struct Parameter {
  const char* name;
  const char* unit;
  float value;
  float min, max;
  bool integer;
  const char* help;
};

enum ParameterId : std::uint8_t {
  kSafeDistance, kSubtendAngle, kApproachAngle, kMaxWalk, kMaxRetries,
  kTimeLimit, kReacquire, kPointsNeeded, kNumParameters
};

class Console : public Sessions {
 public:
  Console();

  void setRequestSink(RequestSink* sink) { sink_ = sink; }
  // Empty or nullptr: no token; moving commands are open to every session.
  // Returns false (and keeps the old token) if it is longer than kMaxAuthToken
  // or contains a space or control byte.
  bool setToken(const char* token);
  bool tokenRequired() const { return token_[0] != '\0'; }
  void setLogControl(LogControl* log) { log_ = log; }
  // Adds an object whose ports `status` reports (caller keeps it alive).
  bool watch(const hal::Object* object);

  // Sessions.  Defined inline on purpose: with no out-of-line virtual
  // function (no key function) the type_info that RTTI-enabled code
  // (tests, sanitizers) needs is emitted where it is used, although this
  // library is built with -fno-rtti.
  void setOutput(Output* out) override { out_ = out; }
  int open() override { return openSession(); }
  void receive(int session, const std::uint8_t* data, std::size_t size) override {
    receiveBytes(session, data, size);
  }
  void close(int session) override { closeSession(session); }
  std::size_t openSessions() const;

  // What the console's observers received.
  void onLines(const msg::LineSet& lines);
  void onTarget(const msg::TargetModel& target);
  void onEvent(const msg::PilotEvent& event);

  // Runs one command line on a session (receive() calls it per line).
  void execute(int session, const char* line);

  const Parameter& parameter(ParameterId id) const { return params_[id]; }
  const Parameter* findParameter(const char* name) const;
  std::uint32_t requestsSent() const { return requests_sent_; }
  std::uint32_t requestsRefused() const { return requests_refused_; }
  std::uint32_t linesRefused() const { return lines_refused_; }
  float frameRateHz() const;   // from LineSet timestamps, 0 until two arrived

 private:
  struct Session {
    bool open = false;
    bool authorised = false;
    std::uint8_t auth_failures = 0;
    LineEditor editor;
  };
  struct Args {
    const char* word[kMaxTokens];
    std::size_t count;
  };
  struct Spec;
  static const Spec kSpecs[];

  void say(int session, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  void broadcast(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  bool sessionValid(int session) const;
  int openSession();
  void receiveBytes(int session, const std::uint8_t* data, std::size_t size);
  void closeSession(int session);
  void fillCommon(msg::PilotRequest& r) const;
  void submit(int session, msg::PilotRequest& r, const char* what);

  void cmdHelp(int s, const Args& a);
  void cmdStatus(int s, const Args& a);
  void cmdModel(int s, const Args& a);
  void sayView(int s, const msg::TargetModel& t);
  void cmdLook(int s, const Args& a);
  void cmdGoto(int s, const Args& a);
  void cmdPush(int s, const Args& a);
  void cmdPushTo(int s, const Args& a);
  void cmdStop(int s, const Args& a);
  void cmdGet(int s, const Args& a);
  void cmdSet(int s, const Args& a);
  void cmdLog(int s, const Args& a);
  void cmdSeg(int s, const Args& a);
  void cmdAuth(int s, const Args& a);
  void cmdQuit(int s, const Args& a);

  Session sessions_[kMaxSessions];
  Output* out_ = nullptr;
  RequestSink* sink_ = nullptr;
  LogControl* log_ = nullptr;
  const hal::Object* watched_[kMaxWatched] = {};
  std::size_t num_watched_ = 0;
  char token_[kMaxAuthToken + 1] = {};
  Parameter params_[kNumParameters];

  msg::LineSet lines_{};
  bool have_lines_ = false;
  static constexpr std::size_t kRateWindow = 16;
  std::uint64_t frame_times_us_[kRateWindow] = {};
  std::size_t frame_count_ = 0;
  msg::TargetModel target_{};
  bool have_target_ = false;
  msg::PilotEvent last_event_{};
  bool have_event_ = false;

  static constexpr std::size_t kRecentRequests = 8;
  struct Recent { std::uint32_t id; std::uint8_t kind; };
  Recent recent_[kRecentRequests] = {};
  std::uint32_t next_request_id_ = 1;
  std::uint32_t requests_sent_ = 0;
  std::uint32_t requests_refused_ = 0;
  std::uint32_t lines_refused_ = 0;
};

// Strict number parsing for the command language: the whole word must be a
// finite decimal number (integer: no fraction or exponent).
bool parseNumber(const char* word, float* out);
bool parseInteger(const char* word, long* out);

}  // namespace hakobu::console
