// The console's client messages: every field checked, bounded, with the reason said.
#include <gtest/gtest.h>

#include <string>

#include "intentguide/console/protocol.hpp"

namespace c = intentguide::console;

TEST(ConsoleProtocol, InputIsParsedWithItsFields) {
  const auto p = c::parseClientMessage(R"({"type":"input","seq":42,"target":[0.5,-0.1,0.2],"clutch":true})");
  ASSERT_TRUE(p.message) << p.error;
  const auto& in = std::get<c::InputMsg>(*p.message);
  EXPECT_EQ(in.seq, 42);
  EXPECT_DOUBLE_EQ(in.target.y(), -0.1);
  EXPECT_TRUE(in.clutch);
}

TEST(ConsoleProtocol, EveryKindOfBadMessageIsRefusedWithTheReason) {
  const std::pair<std::string, std::string> cases[] = {
      {"not json", "not JSON"},
      {"[1,2]", "expected a JSON object"},
      {R"({"seq":1})", "missing field 'type'"},
      {R"({"type":7})", "field 'type': expected a string"},
      {R"({"type":"launch"})", "unknown message type 'launch'"},
      {R"({"type":"input","seq":1,"target":[0,0],"clutch":true})", "field 'target': expected [x, y, z]"},
      {R"({"type":"input","seq":1,"target":[1e9,0,0],"clutch":true})", "field 'target': expected a number in"},
      {R"({"type":"input","seq":1,"target":[0,0,0],"clutch":1})", "field 'clutch': expected true or false"},
      {R"({"type":"input","seq":1,"target":[0,0,0],"clutch":true,"x":1})", "unknown field 'x'"},
      {R"({"type":"input","target":[0,0,0],"clutch":true})", "missing field 'seq'"},
      {R"({"type":"control","action":"steal"})", "field 'action'"},
      {R"({"type":"settings","gain":99})", "field 'gain': expected a number in"},
      {R"({"type":"task","scene":"moon"})", "unknown scene 'moon'"},
      {R"({"type":"task","objects":0})", "field 'objects'"},
  };
  for (const auto& [text, why] : cases) {
    const auto p = c::parseClientMessage(text);
    EXPECT_FALSE(p.message) << text;
    EXPECT_NE(p.error.find(why), std::string::npos) << text << " -> " << p.error;
  }
  const std::string big(c::kMaxMessageBytes + 1, ' ');
  EXPECT_NE(c::parseClientMessage(big).error.find("at most 4096"), std::string::npos);
  std::string deep(2000, '[');  // nesting within the size limit: refused, no stack overflow
  EXPECT_FALSE(c::parseClientMessage(deep).message);
}

TEST(ConsoleProtocol, TheOtherMessages) {
  EXPECT_FALSE(std::get<c::ControlMsg>(*c::parseClientMessage(R"({"type":"control","action":"release"})").message).request);
  const auto s = std::get<c::SettingsMsg>(*c::parseClientMessage(R"({"type":"settings","guidance":false})").message);
  EXPECT_EQ(s.guidance, false);
  EXPECT_FALSE(s.gain);
  const auto t = std::get<c::TaskMsg>(*c::parseClientMessage(R"({"type":"task","scene":"random","objects":6})").message);
  EXPECT_EQ(*t.scene, "random");
  EXPECT_EQ(*t.objects, 6);
  EXPECT_TRUE(std::holds_alternative<c::ResetMsg>(*c::parseClientMessage(R"({"type":"reset"})").message));
}

TEST(ConsoleProtocol, RateLimitIsATokenBucket) {
  c::RateLimit r(100, 10);
  int allowed = 0;
  for (int i = 0; i < 50; ++i) allowed += r.allow(0.0);
  EXPECT_EQ(allowed, 10);       // the burst
  EXPECT_TRUE(r.allow(0.011));  // one more after 10 ms at 100/s
  EXPECT_FALSE(r.allow(0.011));
}
