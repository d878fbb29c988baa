#include "firmware/console/console.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hal/ers7/robot.h"

namespace hakobu::console {

namespace {

constexpr float kDegToRad = 0.017453292519943295f;
constexpr float kRadToDeg = 57.29577951308232f;
constexpr float kMaxGoalMm = 10000.0f;    // farther than any room the robot works in
constexpr float kMaxPushMm = 5000.0f;

const char* const kPointNames[msg::TargetModel::kNumPoints] = {
    "front_left", "front_right", "back_left", "back_right", "front_cross", "back_cross"};

const char* kindName(std::uint8_t kind) {
  switch (kind) {
    case msg::PilotRequest::kGotoTarget: return "goto";
    case msg::PilotRequest::kPushTarget: return "push";
    case msg::PilotRequest::kPushToPose: return "pushto";
    case msg::PilotRequest::kStop: return "stop";
    case msg::PilotRequest::kLook: return "look";
    default: return "?";
  }
}

const char* resultName(std::uint8_t r) {
  switch (r) {
    case msg::PilotEvent::kSuccess: return "success";
    case msg::PilotEvent::kFailure: return "failure";
    case msg::PilotEvent::kAborted: return "aborted";
    default: return "unknown";
  }
}

const char* reasonName(std::uint8_t r) {
  static const char* const kNames[] = {"none", "target lost", "retries exhausted", "timeout",
                                       "box stuck", "unreachable", "stopped", "bad request",
                                       "model incomplete"};
  return r < sizeof(kNames) / sizeof(kNames[0]) ? kNames[r] : "unknown";
}

bool same(const char* a, const char* b) { return std::strcmp(a, b) == 0; }

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// Accepts [+-]digits[.digits][e[+-]digits] with at least one digit before
// the exponent; `integer` forbids the fraction and exponent.
bool wellFormed(const char* w, bool integer) {
  const char* p = w;
  if (*p == '+' || *p == '-') ++p;
  int digits = 0;
  while (isDigit(*p)) { ++p; ++digits; }
  if (!integer && *p == '.') {
    ++p;
    while (isDigit(*p)) { ++p; ++digits; }
  }
  if (digits == 0) return false;
  if (!integer && (*p == 'e' || *p == 'E')) {
    ++p;
    if (*p == '+' || *p == '-') ++p;
    if (!isDigit(*p)) return false;
    while (isDigit(*p)) ++p;
  }
  return *p == '\0' && (p - w) <= 24;
}

}  // namespace

bool parseNumber(const char* word, float* out) {
  if (!wellFormed(word, false)) return false;
  const double v = std::strtod(word, nullptr);
  if (!std::isfinite(v) || std::fabs(v) > 1e30) return false;
  *out = static_cast<float>(v);
  return true;
}

bool parseInteger(const char* word, long* out) {
  if (!wellFormed(word, true)) return false;
  const double v = std::strtod(word, nullptr);
  if (std::fabs(v) > 2147483647.0) return false;
  *out = static_cast<long>(v);
  return true;
}

struct Console::Spec {
  const char* name;
  const char* usage;
  const char* help;
  std::uint8_t min_args, max_args;   // words after the command name
  bool moves;                        // needs auth when a token is configured
  void (Console::*run)(int, const Args&);
};

const Console::Spec Console::kSpecs[] = {
    {"help", "help [COMMAND]", "list commands, or describe one", 0, 1, false, &Console::cmdHelp},
    {"status", "status", "objects, frame rate, queues and drops, vision cost", 0, 0, false,
     &Console::cmdStatus},
    {"model", "model", "the current Target (box) model", 0, 0, false, &Console::cmdModel},
    {"look", "look", "plan head views to complete the model", 0, 0, true, &Console::cmdLook},
    {"goto", "goto front|back|left|right | goto X Y [THETA]",
     "walk to a side of the box, or to X Y mm (object-centric), facing THETA deg", 1, 3, true,
     &Console::cmdGoto},
    {"push", "push ANGLE DIST", "push the box DIST mm along ANGLE deg (object-centric)", 2, 2,
     true, &Console::cmdPush},
    {"pushto", "pushto X Y THETA", "push the box to the world pose X Y mm, THETA deg", 3, 3,
     true, &Console::cmdPushTo},
    {"stop", "stop", "halt at once (never needs auth)", 0, 0, false, &Console::cmdStop},
    {"get", "get [NAME]", "show parameters", 0, 1, false, &Console::cmdGet},
    {"set", "set NAME VALUE", "change a parameter", 2, 2, false, &Console::cmdSet},
    {"log", "log start [FILE] | log stop", "record messages to the stick or a host file", 1, 2,
     false, &Console::cmdLog},
    {"seg", "seg", "segmentation statistics of the latest frame", 0, 0, false, &Console::cmdSeg},
    {"auth", "auth TOKEN", "unlock the moving commands on this session", 1, 1, false,
     &Console::cmdAuth},
    {"quit", "quit", "close this session", 0, 0, false, &Console::cmdQuit},
};

Console::Console()
    : params_{
          // The Pilot's own defaults (firmware/msg/PilotRequest.h): what `hakobu eval` measured.
          {"safe_distance", "mm", msg::kPilotDefaultSafeDistanceMm, 50.0f, 1000.0f, false,
           "clearance kept from the box outline while circling"},
          {"subtend_angle", "deg", msg::kPilotDefaultSubtendAngleRad / kDegToRad, 1.0f, 90.0f, false,
           "step around the box per move"},
          {"approach_angle", "deg", msg::kPilotDefaultApproachAngleRad / kDegToRad, 1.0f, 90.0f, false,
           "bearing error below which the robot walks straight to the goal"},
          {"max_walk", "mm", msg::kPilotDefaultMaxWalkMm, 50.0f, 2000.0f, false, "walked before re-modelling"},
          {"max_retries", "", static_cast<float>(msg::kPilotDefaultMaxRetries), 0.0f, 20.0f, true,
           "re-acquisition and push retries"},
          {"time_limit", "s", 120.0f, 0.0f, 3600.0f, false, "per request, 0 none"},
          {"reacquire", "", 1.0f, 0.0f, 2.0f, true,
           "after moving: 0 head scan, 1 head scan then turn, 2 none"},
          {"points_needed", "", 0.0f, 0.0f, 63.0f, true,
           "bit per model point to complete before moving"},
      } {}

bool Console::setToken(const char* token) {
  const std::size_t n = token ? std::strlen(token) : 0;
  if (n > kMaxAuthToken) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (static_cast<unsigned char>(token[i]) <= ' ' || token[i] == 0x7f) return false;
  for (std::size_t i = 0; i <= kMaxAuthToken; ++i) token_[i] = i < n ? token[i] : '\0';
  for (Session& s : sessions_) s.authorised = false;
  return true;
}

bool Console::watch(const hal::Object* object) {
  if (!object || num_watched_ >= kMaxWatched) return false;
  watched_[num_watched_++] = object;
  return true;
}

bool Console::sessionValid(int s) const {
  return s >= 0 && static_cast<std::size_t>(s) < kMaxSessions && sessions_[s].open;
}

std::size_t Console::openSessions() const {
  std::size_t n = 0;
  for (const Session& s : sessions_) n += s.open ? 1 : 0;
  return n;
}

int Console::openSession() {
  for (std::size_t i = 0; i < kMaxSessions; ++i) {
    if (sessions_[i].open) continue;
    Session& s = sessions_[i];
    s.open = true;
    s.authorised = false;
    s.auth_failures = 0;
    s.editor.reset();
    const int id = static_cast<int>(i);
    say(id, "hakobu console on the ERS-7 (session %d of %u); 'help' lists commands%s", id,
        static_cast<unsigned>(kMaxSessions),
        tokenRequired() ? "; moving commands need 'auth TOKEN'" : "");
    return id;
  }
  return -1;
}

void Console::closeSession(int s) {
  if (!sessionValid(s)) return;
  sessions_[s].open = false;
  sessions_[s].authorised = false;
  sessions_[s].editor.reset();   // a half-typed line is forgotten, never run
}

void Console::receiveBytes(int s, const std::uint8_t* data, std::size_t size) {
  for (std::size_t i = 0; i < size && sessionValid(s); ++i) {
    const LineEditor::Result r = sessions_[s].editor.feed(data[i]);
    if (r == LineEditor::kLine) {
      execute(s, sessions_[s].editor.line());
    } else if (r == LineEditor::kTooLong) {
      ++lines_refused_;
      say(s, "error: line longer than %u bytes refused; nothing done",
          static_cast<unsigned>(kMaxLine));
    }
  }
}

void Console::say(int s, const char* fmt, ...) {
  if (!out_ || !sessionValid(s)) return;
  char buf[kReplyBytes];
  va_list ap;
  va_start(ap, fmt);
  int n = std::vsnprintf(buf, sizeof buf - 2, fmt, ap);
  va_end(ap);
  if (n < 0) return;
  std::size_t len = static_cast<std::size_t>(n) < sizeof buf - 2 ? static_cast<std::size_t>(n)
                                                                 : sizeof buf - 3;
  // Replies are printable ASCII: a byte the client sent (echoed in an error)
  // could otherwise be a telnet IAC (0xff) or a terminal escape.
  for (std::size_t i = 0; i < len; ++i)
    if (static_cast<unsigned char>(buf[i]) < 0x20 || static_cast<unsigned char>(buf[i]) >= 0x7f) buf[i] = '?';
  buf[len++] = '\r';   // telnet's line end
  buf[len++] = '\n';
  out_->write(s, buf, len);
}

void Console::broadcast(const char* fmt, ...) {
  char buf[kReplyBytes];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  if (n < 0) return;
  for (std::size_t i = 0; i < kMaxSessions; ++i)
    if (sessions_[i].open) say(static_cast<int>(i), "%s", buf);
}

void Console::execute(int s, const char* line) {
  if (!sessionValid(s)) return;
  char words[kMaxLine + 1];
  std::size_t n = 0;
  for (; line[n] != '\0' && n < kMaxLine; ++n) words[n] = line[n];
  if (line[n] != '\0') {
    ++lines_refused_;
    say(s, "error: line longer than %u bytes refused; nothing done",
        static_cast<unsigned>(kMaxLine));
    return;
  }
  words[n] = '\0';
  Args args{};
  const char* command = nullptr;
  std::size_t total = 0;
  for (char* p = words; *p != '\0';) {
    while (*p == ' ') *p++ = '\0';
    if (*p == '\0') break;
    if (total == 0) {
      command = p;
    } else if (args.count < kMaxTokens) {
      args.word[args.count++] = p;
    }
    ++total;
    while (*p != '\0' && *p != ' ') ++p;
  }
  if (!command) return;   // an empty line is not an error
  if (*command == '#') return;
  for (const Spec& spec : kSpecs) {
    if (!same(spec.name, command)) continue;
    if (total - 1 < spec.min_args || total - 1 > spec.max_args) {
      say(s, "error: %s: %s arguments; usage: %s", spec.name,
          total - 1 < spec.min_args ? "too few" : "too many", spec.usage);
      return;
    }
    if (spec.moves && tokenRequired() && !sessions_[s].authorised) {
      say(s, "error: %s moves the robot: 'auth TOKEN' first", spec.name);
      return;
    }
    (this->*spec.run)(s, args);
    return;
  }
  // Unknown word: show at most 32 bytes of it, printable only.
  char shown[33];
  std::size_t k = 0;
  for (; command[k] != '\0' && k < 32; ++k)
    shown[k] = (command[k] >= ' ' && command[k] < 0x7f) ? command[k] : '?';
  shown[k] = '\0';
  say(s, "error: unknown command '%s'; 'help' lists commands", shown);
}

void Console::cmdHelp(int s, const Args& a) {
  if (a.count == 1) {
    for (const Spec& spec : kSpecs) {
      if (!same(spec.name, a.word[0])) continue;
      say(s, "%s: %s%s", spec.usage, spec.help, spec.moves ? " (moves: auth)" : "");
      say(s, "ok");
      return;
    }
    say(s, "error: help: no command '%.32s'", a.word[0]);
    return;
  }
  for (const Spec& spec : kSpecs) say(s, "  %-46s %s", spec.usage, spec.help);
  say(s, "units: mm, deg, s; moving commands: look goto push pushto%s",
      tokenRequired() ? " (need auth)" : "");
  say(s, "ok");
}

float Console::frameRateHz() const {
  const std::size_t n = frame_count_ < kRateWindow ? frame_count_ : kRateWindow;
  if (n < 2) return 0.0f;
  const std::uint64_t newest = frame_times_us_[(frame_count_ - 1) % kRateWindow];
  const std::uint64_t oldest = frame_times_us_[(frame_count_ - n) % kRateWindow];
  if (newest <= oldest) return 0.0f;
  return static_cast<float>(static_cast<double>(n - 1) * 1e6 /
                            static_cast<double>(newest - oldest));
}

void Console::cmdStatus(int s, const Args&) {
  say(s, "console: %u/%u sessions, requests %u sent %u refused, %u long lines refused, %s",
      static_cast<unsigned>(openSessions()), static_cast<unsigned>(kMaxSessions),
      static_cast<unsigned>(requests_sent_), static_cast<unsigned>(requests_refused_),
      static_cast<unsigned>(lines_refused_), tokenRequired() ? "auth required" : "no auth");
  if (have_lines_) {
    say(s, "vision: frame %u, %.1f fps, %u segments (%u dropped); cost lookup %u runs %u "
           "regions %u lines %u",
        static_cast<unsigned>(lines_.frame_number), static_cast<double>(frameRateHz()),
        static_cast<unsigned>(lines_.num_segments), static_cast<unsigned>(lines_.dropped_segments),
        static_cast<unsigned>(lines_.cost_lookup), static_cast<unsigned>(lines_.cost_runs),
        static_cast<unsigned>(lines_.cost_regions), static_cast<unsigned>(lines_.cost_lines));
  } else {
    say(s, "vision: no lines received yet");
  }
  say(s, "target: %s, %u views", have_target_ && target_.present ? "present" : "none",
      static_cast<unsigned>(have_target_ ? target_.views : 0));
  if (have_target_ && target_.present && target_.view_status) sayView(s, target_);
  if (have_event_)
    say(s, "last event: request %u %s (%s)", static_cast<unsigned>(last_event_.request_id),
        resultName(last_event_.result), reasonName(last_event_.reason));
  if (log_) say(s, "log: %s%s", log_->active() ? "recording to " : "off", log_->active() ? log_->path() : "");
  for (std::size_t i = 0; i < num_watched_; ++i) {
    const hal::Object& o = *watched_[i];
    for (std::size_t p = 0; p < o.numPorts(); ++p) {
      const hal::Port& port = o.port(p);
      const hal::PortCounters& c = port.counters();
      if (port.kind() == hal::Port::Kind::kSubject) {
        say(s, "  %s.%s.%s.S sent %u", o.name(), port.name(), port.type(),
            static_cast<unsigned>(c.sent));
      } else {
        const auto& obs = static_cast<const hal::ObserverBase&>(port);
        const std::uint32_t gone = c.delivered + c.dropped;
        say(s, "  %s.%s.%s.O queued %u/%u (max %u) delivered %u dropped %u rejected %u", o.name(),
            port.name(), port.type(), static_cast<unsigned>(c.sent > gone ? c.sent - gone : 0),
            static_cast<unsigned>(obs.depth()), static_cast<unsigned>(c.max_depth),
            static_cast<unsigned>(c.delivered), static_cast<unsigned>(c.dropped),
            static_cast<unsigned>(c.rejected));
      }
    }
  }
  say(s, "ok");
}

void Console::cmdModel(int s, const Args&) {
  if (!have_target_ || !target_.present) {
    say(s, "model: none yet (%u views); try 'look'", static_cast<unsigned>(have_target_ ? target_.views : 0));
    say(s, "ok");
    return;
  }
  const msg::TargetModel& t = target_;
  say(s, "model: %s, %u views, frame %u%s", t.resolved ? "orientation resolved" : "orientation ambiguous (180 deg)",
      static_cast<unsigned>(t.views), static_cast<unsigned>(t.frame_number), t.rebuilt ? ", rebuilt after a flip" : "");
  say(s, "  centre %.1f %.1f mm, heading %.1f deg, length %.1f width %.1f height %.1f mm "
         "(measured %.1f), confidence %.2f",
      static_cast<double>(t.x_mm), static_cast<double>(t.y_mm),
      static_cast<double>(t.orientation_rad * kRadToDeg), static_cast<double>(t.length_mm),
      static_cast<double>(t.width_mm), static_cast<double>(t.height_mm),
      static_cast<double>(t.measured_height_mm), static_cast<double>(t.confidence));
  for (std::size_t i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    const msg::FeaturePoint& p = t.points[i];
    say(s, "  %-11s %8.1f %8.1f mm  sigma %6.1f  %s  %u obs", kPointNames[i],
        static_cast<double>(p.x_mm), static_cast<double>(p.y_mm), static_cast<double>(p.sigma_mm),
        p.valid ? "valid  " : "invalid", static_cast<unsigned>(p.observations));
  }
  if (t.view_status) sayView(s, t);
  say(s, "ok");
}

// View planning as the model reports it: the look under way (point, where
// it is predicted, the head angles sent) or why it stopped, and for each
// point it gave up on, why.
void Console::sayView(int s, const msg::TargetModel& t) {
  if (t.view_status == 1 && t.view_point < msg::TargetModel::kNumPoints) {
    say(s, "view: looking at %s (predicted %.1f %.1f mm), head tilt %.1f pan %.1f nod %.1f deg, %u looks done",
        kPointNames[t.view_point], static_cast<double>(t.look_x_mm), static_cast<double>(t.look_y_mm),
        static_cast<double>(t.head_tilt_rad * kRadToDeg), static_cast<double>(t.head_pan_rad * kRadToDeg),
        static_cast<double>(t.head_nod_rad * kRadToDeg), static_cast<unsigned>(t.looks));
  } else {
    say(s, "view: %s, %u looks done%s", msg::viewStatusText(t.view_status), static_cast<unsigned>(t.looks),
        t.view_status == 3 ? "; what is missing cannot be seen from here" : "");
  }
  for (std::size_t i = 0; i < msg::TargetModel::kNumPoints; ++i) {
    if (!(t.unseeable >> i & 1u)) continue;
    if (t.why[i] == 5 && t.side_aspect_x10) {
      say(s, "  %-11s %s (side line %.1f:1 in the image)", kPointNames[i], msg::viewWhyText(t.why[i]),
          t.side_aspect_x10 / 10.0);
    } else {
      say(s, "  %-11s %s", kPointNames[i], msg::viewWhyText(t.why[i]));
    }
  }
}

void Console::fillCommon(msg::PilotRequest& r) const {
  r.reacquire = static_cast<std::uint8_t>(params_[kReacquire].value);
  r.points_needed = static_cast<std::uint8_t>(params_[kPointsNeeded].value);
  r.max_retries = static_cast<std::uint8_t>(params_[kMaxRetries].value);
  r.goal_theta_rad = std::nanf("");
  r.safe_distance_mm = params_[kSafeDistance].value;
  r.subtend_angle_rad = params_[kSubtendAngle].value * kDegToRad;
  r.approach_angle_rad = params_[kApproachAngle].value * kDegToRad;
  r.max_walk_mm = params_[kMaxWalk].value;
  r.time_limit_s = params_[kTimeLimit].value;
}

void Console::submit(int s, msg::PilotRequest& r, const char* what) {
  if (!sink_) {
    say(s, "error: %s: not connected to the pilot; nothing sent", kindName(r.kind));
    return;
  }
  r.request_id = next_request_id_;
  if (!sink_->send(r)) {
    ++requests_refused_;
    say(s, "error: %s: the pilot refused the request (queue full); nothing sent", kindName(r.kind));
    return;
  }
  ++next_request_id_;
  ++requests_sent_;
  recent_[r.request_id % kRecentRequests] = Recent{r.request_id, r.kind};
  say(s, "ok: request %u %s%s", static_cast<unsigned>(r.request_id), kindName(r.kind), what);
}

void Console::cmdLook(int s, const Args&) {
  msg::PilotRequest r{};
  fillCommon(r);
  r.kind = msg::PilotRequest::kLook;
  submit(s, r, "");
}

void Console::cmdGoto(int s, const Args& a) {
  msg::PilotRequest r{};
  fillCommon(r);
  r.kind = msg::PilotRequest::kGotoTarget;
  char what[96];
  if (a.count == 1) {
    const char* side = a.word[0];
    float x = 0, y = 0;
    if (!same(side, "front") && !same(side, "back") && !same(side, "left") && !same(side, "right")) {
      say(s, "error: goto: '%.32s' is not a side (front back left right) and X Y are missing", side);
      return;
    }
    if (!have_target_ || !target_.present) {
      say(s, "error: goto %s: no box model yet, so the side is unknown; 'look' first or give X Y", side);
      return;
    }
    // As the Pilot's own goal at the back: the chest kPilotDefaultStandoffMm
    // from the face (the safe distance is the clearance kept while circling).
    const float off_face = static_cast<float>(ers7::kFootprintFront) + msg::kPilotDefaultStandoffMm;
    const float len = target_.length_mm, wid = target_.width_mm;
    if (!std::isfinite(len) || !std::isfinite(wid) || !(len > 0.0f) || !(wid > 0.0f) ||
        len * 0.5f + off_face > kMaxGoalMm || wid * 0.5f + off_face > kMaxGoalMm) {
      say(s, "error: goto %s: the box model's size (%g x %g mm) gives no usable goal; 'look' again or give X Y",
          side, static_cast<double>(len), static_cast<double>(wid));
      return;
    }
    // Object-centric frame: +x out of the front face; the box is width deep
    // along x and length long along y.
    if (same(side, "front")) x = target_.width_mm * 0.5f + off_face;
    if (same(side, "back")) x = -(target_.width_mm * 0.5f + off_face);
    if (same(side, "left")) y = target_.length_mm * 0.5f + off_face;
    if (same(side, "right")) y = -(target_.length_mm * 0.5f + off_face);
    r.goal_x_mm = x;
    r.goal_y_mm = y;
    std::snprintf(what, sizeof what, " %s (%.0f %.0f mm)", side, static_cast<double>(x), static_cast<double>(y));
  } else {
    float x, y, theta = 0;
    if (!parseNumber(a.word[0], &x) || !parseNumber(a.word[1], &y)) {
      say(s, "error: goto: X and Y must be numbers in mm; usage: goto front|back|left|right | goto X Y [THETA]");
      return;
    }
    if (std::fabs(x) > kMaxGoalMm || std::fabs(y) > kMaxGoalMm) {
      say(s, "error: goto: X and Y must be within +-%.0f mm", static_cast<double>(kMaxGoalMm));
      return;
    }
    if (a.count == 3 && (!parseNumber(a.word[2], &theta) || std::fabs(theta) > 360.0f)) {
      say(s, "error: goto: THETA must be a number of degrees within +-360");
      return;
    }
    r.goal_x_mm = x;
    r.goal_y_mm = y;
    if (a.count == 3) r.goal_theta_rad = theta * kDegToRad;
    std::snprintf(what, sizeof what, " %.0f %.0f mm%s", static_cast<double>(x), static_cast<double>(y),
                  a.count == 3 ? "" : ", facing the box");
  }
  submit(s, r, what);
}

void Console::cmdPush(int s, const Args& a) {
  float angle, dist;
  if (!parseNumber(a.word[0], &angle) || std::fabs(angle) > 360.0f) {
    say(s, "error: push: ANGLE must be a number of degrees within +-360");
    return;
  }
  if (!parseNumber(a.word[1], &dist) || !(dist > 0.0f) || dist > kMaxPushMm) {
    say(s, "error: push: DIST must be a number of mm in (0, %.0f]", static_cast<double>(kMaxPushMm));
    return;
  }
  msg::PilotRequest r{};
  fillCommon(r);
  r.kind = msg::PilotRequest::kPushTarget;
  r.push_angle_rad = angle * kDegToRad;
  r.push_distance_mm = dist;
  char what[64];
  std::snprintf(what, sizeof what, " %.1f deg %.0f mm", static_cast<double>(angle), static_cast<double>(dist));
  submit(s, r, what);
}

void Console::cmdPushTo(int s, const Args& a) {
  float x, y, theta;
  if (!parseNumber(a.word[0], &x) || !parseNumber(a.word[1], &y) ||
      std::fabs(x) > kMaxGoalMm || std::fabs(y) > kMaxGoalMm) {
    say(s, "error: pushto: X and Y must be numbers of mm within +-%.0f", static_cast<double>(kMaxGoalMm));
    return;
  }
  if (!parseNumber(a.word[2], &theta) || std::fabs(theta) > 360.0f) {
    say(s, "error: pushto: THETA must be a number of degrees within +-360");
    return;
  }
  msg::PilotRequest r{};
  fillCommon(r);
  r.kind = msg::PilotRequest::kPushToPose;
  r.world_x_mm = x;
  r.world_y_mm = y;
  r.world_theta_rad = theta * kDegToRad;
  char what[64];
  std::snprintf(what, sizeof what, " %.0f %.0f mm %.1f deg", static_cast<double>(x), static_cast<double>(y),
                static_cast<double>(theta));
  submit(s, r, what);
}

void Console::cmdStop(int s, const Args&) {
  msg::PilotRequest r{};
  fillCommon(r);
  r.kind = msg::PilotRequest::kStop;
  submit(s, r, "");
}

const Parameter* Console::findParameter(const char* name) const {
  for (const Parameter& p : params_)
    if (same(p.name, name)) return &p;
  return nullptr;
}

void Console::cmdGet(int s, const Args& a) {
  for (const Parameter& p : params_) {
    if (a.count == 1 && !same(p.name, a.word[0])) continue;
    say(s, "%s = %g %s  (%g..%g) %s", p.name, static_cast<double>(p.value), p.unit,
        static_cast<double>(p.min), static_cast<double>(p.max), p.help);
    if (a.count == 1) {
      say(s, "ok");
      return;
    }
  }
  if (a.count == 1) {
    say(s, "error: get: no parameter '%.32s'; 'get' lists them", a.word[0]);
    return;
  }
  say(s, "ok");
}

void Console::cmdSet(int s, const Args& a) {
  Parameter* p = const_cast<Parameter*>(findParameter(a.word[0]));
  if (!p) {
    say(s, "error: set: no parameter '%.32s'; 'get' lists them", a.word[0]);
    return;
  }
  float v = 0.0f;
  long iv = 0;
  if (p->integer ? !parseInteger(a.word[1], &iv) : !parseNumber(a.word[1], &v)) {
    say(s, "error: set %s: '%.32s' is not %s", p->name, a.word[1], p->integer ? "an integer" : "a number");
    return;
  }
  if (p->integer) v = static_cast<float>(iv);
  if (v < p->min || v > p->max) {
    say(s, "error: set %s: %g is outside %g..%g %s", p->name, static_cast<double>(v),
        static_cast<double>(p->min), static_cast<double>(p->max), p->unit);
    return;
  }
  p->value = v;
  say(s, "ok: %s = %g %s", p->name, static_cast<double>(v), p->unit);
}

void Console::cmdLog(int s, const Args& a) {
  const bool start = same(a.word[0], "start");
  if (!start && !same(a.word[0], "stop")) {
    say(s, "error: log: '%.32s' is neither start nor stop", a.word[0]);
    return;
  }
  if (!start && a.count == 2) {
    say(s, "error: log stop takes no file");
    return;
  }
  if (!log_) {
    say(s, "error: log: this runtime offers no recorder");
    return;
  }
  char err[128] = {};
  if (start) {
    if (log_->active()) {
      say(s, "error: log: already recording to %.96s; 'log stop' first", log_->path());
      return;
    }
    if (!log_->start(a.count == 2 ? a.word[1] : nullptr, err, sizeof err)) {
      say(s, "error: log start: %s", err);
      return;
    }
    say(s, "ok: recording to %.200s", log_->path());
  } else {
    if (!log_->active()) {
      say(s, "error: log: not recording");
      return;
    }
    if (!log_->stop(err, sizeof err)) {
      say(s, "error: log stop: %s", err);
      return;
    }
    say(s, "ok: recording stopped");
  }
}

void Console::cmdSeg(int s, const Args&) {
  if (!have_lines_) {
    say(s, "error: seg: no frame has been segmented yet");
    return;
  }
  const msg::LineSet& l = lines_;
  const std::size_t n = l.num_segments < msg::LineSet::kMaxSegments ? l.num_segments : msg::LineSet::kMaxSegments;
  say(s, "seg: frame %u, %u segments, %u dropped", static_cast<unsigned>(l.frame_number),
      static_cast<unsigned>(l.num_segments), static_cast<unsigned>(l.dropped_segments));
  // Per colour class: segments, supporting pixels, real ends seen.
  for (unsigned c = 0; c < 256; ++c) {
    unsigned count = 0, pixels = 0, ends = 0, bridged = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const msg::LineSegment& g = l.segments[i];
      if (g.color != c) continue;
      ++count;
      pixels += g.pixels;
      ends += ((g.flags & msg::LineSegment::kValid1) ? 1u : 0u) + ((g.flags & msg::LineSegment::kValid2) ? 1u : 0u);
      bridged += (g.flags & msg::LineSegment::kBridged) ? 1u : 0u;
    }
    if (count)
      say(s, "  colour %u: %u segments, %u pixels, %u/%u real ends, %u bridged", c, count, pixels, ends,
          2 * count, bridged);
  }
  say(s, "  cost: lookup %u runs %u regions %u lines %u (host ns or MIPS instructions)",
      static_cast<unsigned>(l.cost_lookup), static_cast<unsigned>(l.cost_runs),
      static_cast<unsigned>(l.cost_regions), static_cast<unsigned>(l.cost_lines));
  say(s, "ok");
}

void Console::cmdAuth(int s, const Args& a) {
  Session& session = sessions_[s];
  if (!tokenRequired()) {
    say(s, "ok: no token is configured; every command is open");
    return;
  }
  // Compare every byte so the time taken does not reveal the matching prefix.
  const char* given = a.word[0];
  unsigned diff = 0;
  std::size_t i = 0;
  for (; i < kMaxAuthToken; ++i) {
    const char g = given[i];
    diff |= static_cast<unsigned>(static_cast<unsigned char>(g) ^ static_cast<unsigned char>(token_[i]));
    if (g == '\0') break;
  }
  if (i == kMaxAuthToken && given[i] != '\0') diff |= 1;
  if (diff == 0) {
    session.authorised = true;
    session.auth_failures = 0;
    say(s, "ok: authorised");
    return;
  }
  ++session.auth_failures;
  if (session.auth_failures >= kMaxAuthFailures) {
    say(s, "error: auth: wrong token; %u failures, closing", static_cast<unsigned>(kMaxAuthFailures));
    if (out_) out_->hangUp(s);
    close(s);
    return;
  }
  say(s, "error: auth: wrong token");
}

void Console::cmdQuit(int s, const Args&) {
  say(s, "ok: bye");
  if (out_) out_->hangUp(s);
  close(s);
}

void Console::onLines(const msg::LineSet& lines) {
  lines_ = lines;
  have_lines_ = true;
  frame_times_us_[frame_count_ % kRateWindow] = lines.timestamp_us;
  ++frame_count_;
}

void Console::onTarget(const msg::TargetModel& target) {
  target_ = target;
  have_target_ = true;
}

void Console::onEvent(const msg::PilotEvent& e) {
  last_event_ = e;
  have_event_ = true;
  const Recent& r = recent_[e.request_id % kRecentRequests];
  const char* kind = r.id == e.request_id ? kindName(r.kind) : "?";
  char text[sizeof e.text + 1];
  std::size_t n = 0;
  for (; n < sizeof e.text && e.text[n] != '\0'; ++n)
    text[n] = (e.text[n] >= ' ' && e.text[n] < 0x7f) ? e.text[n] : '?';
  text[n] = '\0';
  broadcast("event: request %u %s %s (%s): error %.1f mm %.1f deg, %u cycles%s%s",
            static_cast<unsigned>(e.request_id), kind, resultName(e.result), reasonName(e.reason),
            static_cast<double>(e.error_mm), static_cast<double>(e.error_rad * kRadToDeg),
            static_cast<unsigned>(e.cycles), n ? ": " : "", text);
}

}  // namespace hakobu::console
