#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "hal/host/stub_check.h"
#include "host-tests/runtime/test_objects.h"

using namespace hakobu;

namespace {

const char* kConsumerStub =
    "ObjectName : Consumer\n"
    "NumOfOSubject   : 1\n"
    "NumOfOObserver  : 2\n"
    "Service : \"Consumer.Cmd.HeadCommand.O\", null, NotifyCmd()\n"
    "Service : \"Consumer.Lines.LineSet.O\", null, NotifyLines()\n"
    "Service : \"Consumer.Odometry.Odometry.S\", null, null\n";

std::string check(const std::string& stub_text) {
  auto stub = std::make_unique<config::StubCfg>();
  config::Errors errors;
  EXPECT_TRUE(config::parseStubCfg(stub_text.data(), stub_text.size(), "stub.cfg", stub.get(), &errors));
  test::Consumer consumer;
  bool ok = host::checkStub(consumer, *stub, &errors);
  std::string all;
  char buf[512];
  for (std::size_t i = 0; i < errors.count(); ++i) all += std::string(errors.format(i, buf, sizeof buf)) + "\n";
  EXPECT_EQ(ok, all.empty());
  return all;
}

std::string replaced(const char* from, const char* to) {
  std::string s = kConsumerStub;
  s.replace(s.find(from), std::string(from).size(), to);
  return s;
}

}  // namespace

TEST(StubCheck, AMatchingStubPasses) { EXPECT_EQ(check(kConsumerStub), ""); }

TEST(StubCheck, DriftBetweenCodeAndStubIsReported) {
  std::string renamed = kConsumerStub;
  for (std::size_t at; (at = renamed.find("Consumer")) != std::string::npos;) renamed.replace(at, 8, "Other");
  EXPECT_EQ(check(renamed), "stub.cfg:0: ObjectName is 'Other' but the object is called 'Consumer'\n");
  EXPECT_EQ(check(replaced("Consumer.Lines.LineSet.O", "Consumer.Lines.TargetModel.O")),
            "stub.cfg:5: Consumer.Lines carries LineSet in the code, not TargetModel\n");
  EXPECT_EQ(check(replaced("Consumer.Lines.LineSet.O", "Consumer.Lnes.LineSet.O")),
            "stub.cfg:5: Consumer has no observer port 'Lnes'\n"
            "stub.cfg:0: observer port Consumer.Lines.LineSet is not in the stub\n");
  std::string swapped =
      "ObjectName : Consumer\nNumOfOSubject : 1\nNumOfOObserver : 2\n"
      "Service : \"Consumer.Lines.LineSet.O\", null, NotifyLines()\n"
      "Service : \"Consumer.Cmd.HeadCommand.O\", null, NotifyCmd()\n"
      "Service : \"Consumer.Odometry.Odometry.S\", null, null\n";
  EXPECT_EQ(check(swapped),
            "stub.cfg:4: observer Consumer.Lines is observer number 2 in the code but 1 here\n"
            "stub.cfg:5: observer Consumer.Cmd is observer number 1 in the code but 2 here\n");
}
