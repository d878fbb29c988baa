// The console's line editor and command language, without any network.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>
#include <cstring>
#include <string>

#include "control/pilot.h"
#include "firmware/console/ConsoleObject.h"
#include "firmware/console/console.h"
#include "firmware/console/line_editor.h"
#include "firmware/log/reader.h"
#include "host-tests/console/console_fixture.h"

namespace hakobu::console {
namespace {

using testing::RecordingOutput;
using testing::RecordingSink;

std::vector<std::string> editLines(const std::string& bytes, unsigned* too_long = nullptr) {
  LineEditor ed;
  std::vector<std::string> out;
  for (unsigned char b : bytes) {
    const auto r = ed.feed(b);
    if (r == LineEditor::kLine) out.emplace_back(ed.line(), ed.length());
    if (r == LineEditor::kTooLong && too_long) ++*too_long;
  }
  return out;
}

struct EditCase {
  const char* name;
  std::string bytes;
  std::vector<std::string> lines;
};
// Readable test parameters (gtest prints unknown structs as raw bytes).
static void PrintTo(const EditCase& c, std::ostream* os) { *os << c.name; }

class LineEditorTable : public ::testing::TestWithParam<EditCase> {};

TEST_P(LineEditorTable, GivesTheLinesAPersonTyped) {
  EXPECT_EQ(editLines(GetParam().bytes), GetParam().lines) << GetParam().name;
}

const std::string kIac = "\xff";
INSTANTIATE_TEST_SUITE_P(
    Cases, LineEditorTable,
    ::testing::Values(
        EditCase{"lf", "help\n", {"help"}},
        EditCase{"crlf", "help\r\nstatus\r\n", {"help", "status"}},
        EditCase{"cr nul (telnet)", std::string("help\r\0stop\r\0", 12), {"help", "stop"}},
        EditCase{"bare cr", "a\rb\r", {"a", "b"}},
        EditCase{"empty lines count", "\r\n\n", {"", ""}},
        EditCase{"backspace", "hepp\b\blp\n", {"help"}},
        EditCase{"del", "stopx\x7f\n", {"stop"}},
        EditCase{"backspace at start", "\b\bgo\n", {"go"}},
        EditCase{"tab is a space", "get\tmax_walk\n", {"get max_walk"}},
        EditCase{"will/do negotiation", kIac + "\xfb\x01" + kIac + "\xfd\x03" + "look\r\n", {"look"}},
        EditCase{"subnegotiation", kIac + "\xfa\x18\x00xterm" + kIac + "\xf0" + "seg\n", {"seg"}},
        EditCase{"iac iac dropped", "a" + kIac + kIac + "b\n", {"ab"}},
        EditCase{"two-byte command (IP)", "st" + kIac + "\xf4" + "op\n", {"stop"}},
        EditCase{"control bytes dropped", "he\x01\x1bl\x02p\n", {"help"}}),
    [](const ::testing::TestParamInfo<EditCase>& i) {
      std::string n;
      for (const char* p = i.param.name; *p; ++p) n += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
      return n;
    });

TEST(LineEditor, LineOfExactlyTheLimitIsKept) {
  unsigned too_long = 0;
  const auto lines = editLines(std::string(kMaxLine, 'a') + "\n", &too_long);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].size(), kMaxLine);
  EXPECT_EQ(too_long, 0u);
}

TEST(LineEditor, LongerLineIsRefusedWholeAndTheNextLineIsClean) {
  unsigned too_long = 0;
  const auto lines = editLines(std::string(kMaxLine + 1, 'a') + "\b\b\nstop\n", &too_long);
  EXPECT_EQ(too_long, 1u);
  EXPECT_EQ(lines, std::vector<std::string>{"stop"});
}

class ConsoleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    console.setOutput(&out);
    console.setRequestSink(&sink);
    s = console.open();
    ASSERT_GE(s, 0);
    out.take(s);   // greeting
  }
  std::vector<std::string> run(const std::string& line, int session = -1) {
    const int id = session < 0 ? s : session;
    const std::string bytes = line + "\r\n";
    console.receive(id, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    return out.take(id);
  }
  std::string last(const std::string& line) {
    const auto l = run(line);
    return l.empty() ? std::string() : l.back();
  }
  static msg::TargetModel box() {
    msg::TargetModel t{};
    t.present = 1;
    t.resolved = 1;
    t.views = 3;
    t.length_mm = 400;
    t.width_mm = 200;
    t.height_mm = 100;
    return t;
  }
  Console console;
  RecordingOutput out;
  RecordingSink sink;
  int s = -1;
};

TEST_F(ConsoleTest, HelpListsEveryCommandAndEndsWithOk) {
  const auto l = run("help");
  ASSERT_FALSE(l.empty());
  EXPECT_EQ(l.back(), "ok");
  std::string all;
  for (const auto& x : l) all += x + "\n";
  for (const char* c : {"help", "status", "model", "look", "goto", "push", "pushto", "stop", "get",
                        "set", "log", "seg", "auth", "quit"})
    EXPECT_NE(all.find(std::string("  ") + c), std::string::npos) << c;
}

// Each bad line: exactly one error line, no request, no parameter change.
class BadCommand : public ConsoleTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(BadCommand, GetsOneErrorLineAndChangesNothing) {
  console.onTarget(box());
  const float before = console.parameter(kMaxWalk).value;
  const auto l = run(GetParam());
  ASSERT_EQ(l.size(), 1u) << GetParam();
  EXPECT_EQ(l[0].rfind("error: ", 0), 0u) << l[0];
  EXPECT_TRUE(sink.sent.empty()) << GetParam();
  EXPECT_EQ(console.parameter(kMaxWalk).value, before);
  EXPECT_EQ(console.requestsSent(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadCommand,
    ::testing::Values("fly", "GOTO back", "goto", "goto sideways", "goto 1 2 3 4", "goto 1",
                      "goto 1e40 0", "goto nan 0", "goto inf 0", "goto 0x10 0", "goto 1.2.3 0",
                      "goto 100 100 720", "push", "push 90", "push 90 -10", "push 90 0",
                      "push abc 100", "push 90 99999", "pushto 1 2", "pushto 1 2 x",
                      "pushto 20000 0 0", "stop now", "look harder", "set max_walk",
                      "set max_walk 1", "set max_walk 1e9", "set max_walk fast", "set speed 3",
                      "set max_retries 2.5", "get nothing", "log", "log pause", "log stop x",
                      "log start", "seg", "help fly", "status all", "quit now", "auth",
                      "auth a b"));

TEST_F(ConsoleTest, GotoSideStandsTheChestAtTheFaceAndSendsThePilotsDefaults) {
  EXPECT_EQ(last("goto back").rfind("error: goto back: no box model", 0), 0u);
  console.onTarget(box());
  EXPECT_EQ(last("goto back").rfind("ok: request 1 goto back", 0), 0u);
  EXPECT_EQ(last("goto left").rfind("ok: request 2 goto", 0), 0u);
  ASSERT_EQ(sink.sent.size(), 2u);
  const msg::PilotRequest& r = sink.sent[0];
  EXPECT_EQ(r.kind, msg::PilotRequest::kGotoTarget);
  EXPECT_EQ(r.request_id, 1u);
  // The chest 60 mm from the face, as the Pilot's own goal at the back (control::backGoalX).
  EXPECT_FLOAT_EQ(r.goal_x_mm, control::backGoalX(200.0f, 60.0f));
  EXPECT_FLOAT_EQ(r.goal_y_mm, 0.0f);
  EXPECT_TRUE(std::isnan(r.goal_theta_rad));
  EXPECT_FLOAT_EQ(sink.sent[1].goal_y_mm, 200.0f + 120.0f + 60.0f);
  // The request fields the evaluation measured (control::makePilotRequest).
  const msg::PilotRequest d = control::makePilotRequest(msg::PilotRequest::kGotoTarget, 1);
  EXPECT_FLOAT_EQ(r.safe_distance_mm, d.safe_distance_mm);
  EXPECT_FLOAT_EQ(r.subtend_angle_rad, d.subtend_angle_rad);
  EXPECT_FLOAT_EQ(r.approach_angle_rad, d.approach_angle_rad);
  EXPECT_FLOAT_EQ(r.max_walk_mm, d.max_walk_mm);
  EXPECT_EQ(r.max_retries, d.max_retries);
}

// Regression (fuzz_console): a model with a NaN, infinite or absurd size
// made `goto SIDE` send a NaN or far-away goal.
TEST_F(ConsoleTest, GotoSideRefusesAModelWithoutAUsableSize) {
  for (float bad : {std::nanf(""), INFINITY, -200.0f, 0.0f, 1e9f}) {
    msg::TargetModel t = box();
    t.width_mm = bad;
    console.onTarget(t);
    const auto l = run("goto front");
    ASSERT_EQ(l.size(), 1u);
    EXPECT_EQ(l[0].rfind("error: goto front: the box model's size", 0), 0u) << l[0];
  }
  EXPECT_TRUE(sink.sent.empty());
}

TEST_F(ConsoleTest, GotoXYThetaAndPushAndPushToFillTheirFields) {
  EXPECT_EQ(last("goto -300 50 90").rfind("ok: request 1 goto", 0), 0u);
  EXPECT_EQ(last("push 180 400").rfind("ok: request 2 push", 0), 0u);
  EXPECT_EQ(last("pushto 1000 -500 45").rfind("ok: request 3 pushto", 0), 0u);
  ASSERT_EQ(sink.sent.size(), 3u);
  EXPECT_FLOAT_EQ(sink.sent[0].goal_x_mm, -300.0f);
  EXPECT_FLOAT_EQ(sink.sent[0].goal_y_mm, 50.0f);
  EXPECT_NEAR(sink.sent[0].goal_theta_rad, 1.5707963f, 1e-6);
  EXPECT_EQ(sink.sent[1].kind, msg::PilotRequest::kPushTarget);
  EXPECT_NEAR(sink.sent[1].push_angle_rad, 3.1415927f, 1e-6);
  EXPECT_FLOAT_EQ(sink.sent[1].push_distance_mm, 400.0f);
  EXPECT_EQ(sink.sent[2].kind, msg::PilotRequest::kPushToPose);
  EXPECT_FLOAT_EQ(sink.sent[2].world_x_mm, 1000.0f);
  EXPECT_FLOAT_EQ(sink.sent[2].world_y_mm, -500.0f);
  EXPECT_NEAR(sink.sent[2].world_theta_rad, 0.78539816f, 1e-6);
}

TEST_F(ConsoleTest, SetChangesWhatLaterRequestsCarry) {
  EXPECT_EQ(last("set safe_distance 250"), "ok: safe_distance = 250 mm");
  EXPECT_EQ(last("set max_retries 5"), "ok: max_retries = 5 ");
  EXPECT_EQ(run("get safe_distance").front().rfind("safe_distance = 250 mm", 0), 0u);
  last("look");
  ASSERT_EQ(sink.sent.size(), 1u);
  EXPECT_EQ(sink.sent[0].kind, msg::PilotRequest::kLook);
  EXPECT_FLOAT_EQ(sink.sent[0].safe_distance_mm, 250.0f);
  EXPECT_EQ(sink.sent[0].max_retries, 5);
}

TEST_F(ConsoleTest, RefusedRequestIsReportedAndNotCounted) {
  sink.refuse = true;
  EXPECT_EQ(last("stop").rfind("error: stop: the pilot refused", 0), 0u);
  EXPECT_EQ(console.requestsRefused(), 1u);
  sink.refuse = false;
  EXPECT_EQ(last("stop"), "ok: request 1 stop");   // the id was not used up
}

TEST_F(ConsoleTest, MovingCommandsNeedAuthWhenATokenIsConfigured) {
  ASSERT_TRUE(console.setToken("s3cret"));
  EXPECT_FALSE(console.setToken("has space"));
  EXPECT_FALSE(console.setToken(std::string(kMaxAuthToken + 1, 'x').c_str()));
  for (const char* c : {"look", "goto 0 0", "push 0 100", "pushto 0 0 0"}) {
    const auto l = run(c);
    ASSERT_EQ(l.size(), 1u);
    EXPECT_EQ(l[0].rfind("error: ", 0), 0u) << c;
    EXPECT_NE(l[0].find("auth TOKEN"), std::string::npos);
  }
  EXPECT_TRUE(sink.sent.empty());
  EXPECT_EQ(last("stop"), "ok: request 1 stop");   // stopping is never locked
  EXPECT_EQ(last("auth wrong"), "error: auth: wrong token");
  EXPECT_EQ(last("auth s3cre"), "error: auth: wrong token");
  EXPECT_EQ(last("auth s3cret"), "ok: authorised");
  EXPECT_EQ(last("look"), "ok: request 2 look");
  // Another session is not authorised by this one.
  const int other = console.open();
  out.take(other);
  EXPECT_EQ(run("look", other).back().rfind("error: look moves the robot", 0), 0u);
}

TEST_F(ConsoleTest, ThreeWrongTokensHangUp) {
  ASSERT_TRUE(console.setToken("tok"));
  run("auth a");
  run("auth b");
  EXPECT_EQ(last("auth c").rfind("error: auth: wrong token; 3 failures", 0), 0u);
  EXPECT_EQ(out.hung_up, std::vector<int>{s});
  EXPECT_EQ(console.openSessions(), 0u);
}

TEST_F(ConsoleTest, TooLongLineGetsOneErrorAndDoesNothing) {
  const auto l = run("stop " + std::string(kMaxLine, 'x'));
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], "error: line longer than 256 bytes refused; nothing done");
  EXPECT_TRUE(sink.sent.empty());
  EXPECT_EQ(console.linesRefused(), 1u);
}

TEST_F(ConsoleTest, SessionsAreBoundedAndAClosedHalfLineNeverRuns) {
  std::vector<int> ids{s};
  for (std::size_t i = 1; i < kMaxSessions; ++i) ids.push_back(console.open());
  for (int id : ids) EXPECT_GE(id, 0);
  EXPECT_EQ(console.open(), -1);
  const std::string half = "sto";
  console.receive(ids[1], reinterpret_cast<const std::uint8_t*>(half.data()), half.size());
  console.close(ids[1]);
  const int again = console.open();
  EXPECT_EQ(again, ids[1]);
  const std::string rest = "p\r\n";
  console.receive(again, reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size());
  EXPECT_TRUE(sink.sent.empty());   // "p" alone is an unknown command, not "stop"
  out.take(again);
}

TEST_F(ConsoleTest, EventsReachEverySessionWithTheRequestKind) {
  const int other = console.open();
  out.take(other);
  last("push 0 300");
  msg::PilotEvent e{};
  e.request_id = 1;
  e.result = msg::PilotEvent::kFailure;
  e.reason = msg::PilotEvent::kTargetLost;
  e.cycles = 4;
  e.error_mm = 12.5f;
  msg::setText(e.text, "lost the box\x01");
  console.onEvent(e);
  for (int id : {s, other}) {
    const auto l = out.take(id);
    ASSERT_EQ(l.size(), 1u);
    EXPECT_EQ(l[0], "event: request 1 push failure (target lost): error 12.5 mm 0.0 deg, 4 cycles: lost the box?");
  }
}

TEST_F(ConsoleTest, ModelSegAndStatusReportWhatTheObserversGot) {
  EXPECT_EQ(run("model").front().rfind("model: none yet", 0), 0u);
  console.onTarget(box());
  const auto m = run("model");
  ASSERT_EQ(m.size(), 2u + msg::TargetModel::kNumPoints + 1u);
  EXPECT_NE(m[1].find("length 400.0 width 200.0 height 100.0 mm"), std::string::npos) << m[1];
  msg::LineSet l{};
  for (std::uint32_t i = 0; i < 5; ++i) {
    l.frame_number = i;
    l.timestamp_us = 1000000u + i * 33367u;
    l.num_segments = 2;
    l.segments[0].color = 1;
    l.segments[0].pixels = 100;
    l.segments[0].flags = msg::LineSegment::kValid1;
    l.segments[1].color = 2;
    l.segments[1].pixels = 50;
    l.cost_runs = 77;
    console.onLines(l);
  }
  EXPECT_NEAR(console.frameRateHz(), 29.97f, 0.01f);
  const auto seg = run("seg");
  ASSERT_EQ(seg.size(), 5u);
  EXPECT_EQ(seg[1], "  colour 1: 1 segments, 100 pixels, 1/2 real ends, 0 bridged");
  EXPECT_EQ(seg[2], "  colour 2: 1 segments, 50 pixels, 0/2 real ends, 0 bridged");
  const auto st = run("status");
  EXPECT_EQ(st.back(), "ok");
  EXPECT_NE(st[1].find("frame 4, 30.0 fps"), std::string::npos) << st[1];
  EXPECT_NE(st[1].find("runs 77"), std::string::npos);
}

// View planning's state from the TargetModel: the look under way in model
// and status; when stuck, each point given up on and why.
TEST_F(ConsoleTest, ModelAndStatusShowViewPlanning) {
  msg::TargetModel t = box();
  t.view_status = 1;
  t.view_point = msg::TargetModel::kBackLeft;
  t.look_x_mm = 570;
  t.look_y_mm = 141;
  t.head_tilt_rad = -0.349066f;
  t.head_pan_rad = 0.174533f;
  t.head_nod_rad = 0;
  t.looks = 4;
  console.onTarget(t);
  auto m = run("model");
  ASSERT_EQ(m.size(), 2u + msg::TargetModel::kNumPoints + 2u);
  EXPECT_EQ(m[m.size() - 2],
            "view: looking at back_left (predicted 570.0 141.0 mm), head tilt -20.0 pan 10.0 nod 0.0 deg, 4 looks done");
  auto st = run("status");
  bool found = false;
  for (const std::string& l : st) found = found || l.rfind("view: looking at back_left", 0) == 0;
  EXPECT_TRUE(found);
  t.view_status = 3;
  t.view_point = msg::TargetModel::kNoPoint;
  t.unseeable = (1u << msg::TargetModel::kFrontIntersection) | (1u << msg::TargetModel::kBackRight);
  t.why[msg::TargetModel::kFrontIntersection] = 5;
  t.why[msg::TargetModel::kBackRight] = 1;
  t.side_aspect_x10 = 12;
  t.looks = 6;
  console.onTarget(t);
  m = run("model");
  ASSERT_EQ(m.size(), 2u + msg::TargetModel::kNumPoints + 4u);
  EXPECT_EQ(m[m.size() - 4], "view: stuck, 6 looks done; what is missing cannot be seen from here");
  EXPECT_EQ(m[m.size() - 3], "  back_right  out of the head's range");
  EXPECT_EQ(m[m.size() - 2], "  front_cross too foreshortened from here (side line 1.2:1 in the image)");
  // No plan (planning off, the Pilot owns the head): no view lines.
  t.view_status = 0;
  console.onTarget(t);
  EXPECT_EQ(run("model").size(), 2u + msg::TargetModel::kNumPoints + 1u);
}

struct FakeLog : LogControl {
  bool on = false;
  std::string where;
  bool start(const char* p, char* err, std::size_t cap) override {
    if (p && std::strchr(p, '/')) {
      std::snprintf(err, cap, "'%s' is not an 8.3 name", p);
      return false;
    }
    where = p ? p : "HAKOBU.LOG";
    on = true;
    return true;
  }
  bool stop(char*, std::size_t) override {
    on = false;
    return true;
  }
  bool active() const override { return on; }
  const char* path() const override { return where.c_str(); }
};

TEST_F(ConsoleTest, LogStartStopGoesThroughTheRuntimesRecorder) {
  EXPECT_EQ(last("log start"), "error: log: this runtime offers no recorder");
  FakeLog log;
  console.setLogControl(&log);
  EXPECT_EQ(last("log start a/b"), "error: log start: 'a/b' is not an 8.3 name");
  EXPECT_FALSE(log.on);
  EXPECT_EQ(last("log start RUN1.LOG"), "ok: recording to RUN1.LOG");
  EXPECT_EQ(last("log start X.LOG").rfind("error: log: already recording", 0), 0u);
  EXPECT_EQ(last("log stop"), "ok: recording stopped");
  EXPECT_EQ(last("log stop"), "error: log: not recording");
}

// Regression (fuzz_console): bytes >= 0x80 a client typed came back in error
// replies; 0xff would reach telnet as IAC.  Replies are printable ASCII.
TEST_F(ConsoleTest, RepliesNeverEchoNonAsciiBytes) {
  for (const char* line : {"log start\xc7X.LOG", "fly\xe9", "get \x80\x81", "set \xc3\xa9t\xc3\xa9 1"}) {
    const auto l = run(line);
    ASSERT_EQ(l.size(), 1u) << line;
    EXPECT_EQ(l[0].rfind("error: ", 0), 0u) << l[0];
    for (unsigned char ch : l[0]) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << line;
  }
}

TEST_F(ConsoleTest, QuitSaysByeAndHangsUp) {
  EXPECT_EQ(last("quit"), "ok: bye");
  EXPECT_EQ(out.hung_up, std::vector<int>{s});
  EXPECT_EQ(console.openSessions(), 0u);
}

TEST(ParseNumber, AcceptsDecimalsOnly) {
  float f = 0;
  long i = 0;
  EXPECT_TRUE(parseNumber("-12.5", &f));
  EXPECT_EQ(f, -12.5f);
  EXPECT_TRUE(parseNumber("1e3", &f));
  EXPECT_EQ(f, 1000.0f);
  EXPECT_TRUE(parseNumber(".5", &f));
  for (const char* bad : {"", "-", ".", "1e", "nan", "inf", "0x1", "1,5", "1 ", "++1", "1e400"})
    EXPECT_FALSE(parseNumber(bad, &f)) << bad;
  EXPECT_TRUE(parseInteger("42", &i));
  EXPECT_EQ(i, 42);
  EXPECT_FALSE(parseInteger("4.2", &i));
  EXPECT_FALSE(parseInteger("99999999999", &i));
}

// The Console object: its ports match its stub.cfg, requests leave through
// the Request subject, and what the observers deliver reaches the console.
struct CapturingTransport : hal::Transport {
  std::vector<msg::PilotRequest> got;
  bool full = false;
  bool publish(hal::Port&, const void* d, std::size_t n) override {
    if (full || n != sizeof(msg::PilotRequest)) return false;
    msg::PilotRequest r;
    std::memcpy(&r, d, sizeof r);
    got.push_back(r);
    return true;
  }
  void assertReady(hal::Port&) override {}
};

TEST(ConsoleObject, PortsMatchTheObjectPlan) {
  ConsoleObject o;
  EXPECT_STREQ(o.name(), "Console");
  ASSERT_EQ(o.numPorts(), 4u);
  struct Want { const char* name; const char* type; hal::Port::Kind kind; };
  const Want want[] = {{"Request", "PilotRequest", hal::Port::Kind::kSubject},
                       {"Lines", "LineSet", hal::Port::Kind::kObserver},
                       {"Target", "TargetModel", hal::Port::Kind::kObserver},
                       {"Event", "PilotEvent", hal::Port::Kind::kObserver}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_STREQ(o.port(i).name(), want[i].name);
    EXPECT_STREQ(o.port(i).type(), want[i].type);
    EXPECT_EQ(o.port(i).kind(), want[i].kind);
  }
  auto& lines = static_cast<hal::ObserverBase&>(*o.findPort("Lines", hal::Port::Kind::kObserver));
  EXPECT_EQ(lines.overflow(), hal::Overflow::kNewestWins);
  auto& ev = static_cast<hal::ObserverBase&>(*o.findPort("Event", hal::Port::Kind::kObserver));
  EXPECT_EQ(ev.overflow(), hal::Overflow::kReject);
}

TEST(ConsoleObject, CommandsLeaveThroughRequestAndDeliveriesReachTheConsole) {
  ConsoleObject o;
  RecordingOutput out;
  o.sessions().setOutput(&out);
  const int s = o.sessions().open();
  out.take(s);
  const std::string stop = "stop\r\n";
  o.sessions().receive(s, reinterpret_cast<const std::uint8_t*>(stop.data()), stop.size());
  EXPECT_EQ(out.take(s).back().rfind("error: stop: the pilot refused", 0), 0u);   // not connected
  CapturingTransport t;
  static_cast<hal::SubjectBase&>(*o.findPort("Request", hal::Port::Kind::kSubject)).bind(&t);
  o.sessions().receive(s, reinterpret_cast<const std::uint8_t*>(stop.data()), stop.size());
  ASSERT_EQ(t.got.size(), 1u);
  EXPECT_EQ(t.got[0].kind, msg::PilotRequest::kStop);
  msg::TargetModel m{};
  m.present = 1;
  m.views = 7;
  o.findPort("Target", hal::Port::Kind::kObserver);
  static_cast<hal::ObserverBase&>(*o.findPort("Target", hal::Port::Kind::kObserver)).deliver(&m);
  const std::string st = "status\r\n";
  o.sessions().receive(s, reinterpret_cast<const std::uint8_t*>(st.data()), st.size());
  const auto l = out.take(s);
  bool saw_target = false, saw_port = false;
  for (const auto& x : l) {
    saw_target |= x == "target: present, 7 views";
    saw_port |= x.find("Console.Request.PilotRequest.S sent 1") != std::string::npos;
  }
  EXPECT_TRUE(saw_target);
  EXPECT_TRUE(saw_port);
}

// `log start FILE` records what the object's observers receive and the
// requests it sends; `log stop` closes a log the log reader accepts whole.
TEST(ConsoleObject, LogStartStopRecordsAReadableLog) {
  ConsoleObject o;
  RecordingOutput out;
  CapturingTransport t;
  static_cast<hal::SubjectBase&>(*o.findPort("Request", hal::Port::Kind::kSubject)).bind(&t);
  o.sessions().setOutput(&out);
  const int s = o.sessions().open();
  out.take(s);
  auto say = [&](const std::string& line) {
    const std::string b = line + "\r\n";
    o.sessions().receive(s, reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
    const auto l = out.take(s);
    return l.empty() ? std::string() : l.back();
  };
  const std::string path = ::testing::TempDir() + "/console-log-test.hlog";
  std::remove(path.c_str());
  EXPECT_EQ(say("log start /no/such/dir/x.hlog").rfind("error: log start: cannot create /no/such/dir/x.hlog", 0), 0u);
  EXPECT_FALSE(o.recorder().active());
  EXPECT_EQ(say("log start " + path), "ok: recording to " + path);
  msg::TargetModel m{};
  m.present = 1;
  m.views = 2;
  m.timestamp_us = 5000;
  static_cast<hal::ObserverBase&>(*o.findPort("Target", hal::Port::Kind::kObserver)).deliver(&m);
  EXPECT_EQ(say("push 45 200").rfind("ok: request 1 push", 0), 0u);
  EXPECT_EQ(say("log stop"), "ok: recording stopped");
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(bytes.empty());
  log::LogReader r(bytes.data(), bytes.size());
  EXPECT_TRUE(r.headerValid());
  log::Record rec;
  log::LogError err;
  int targets = 0, requests = 0, errors = 0, records = 0;
  for (;;) {
    const auto n = r.next(&rec, &err);
    if (n == log::LogReader::Next::kEnd) break;
    if (n == log::LogReader::Next::kError) { ++errors; continue; }
    ++records;
    msg::TargetModel tm;
    msg::PilotRequest pr;
    if (log::decode(rec, &tm)) {
      ++targets;
      EXPECT_EQ(tm.views, 2u);
      EXPECT_EQ(rec.timestamp_us, 5000u);
    }
    if (log::decode(rec, &pr)) {
      ++requests;
      EXPECT_FLOAT_EQ(pr.push_distance_mm, 200.0f);
    }
  }
  EXPECT_EQ(errors, 0);
  EXPECT_EQ(targets, 1);
  EXPECT_EQ(requests, 1);
  EXPECT_EQ(records, 4);   // two text records: started, stopped
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hakobu::console
