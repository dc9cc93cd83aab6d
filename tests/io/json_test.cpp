#include "conisim/io/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace conisim::io {
namespace {

TEST(Json, EscapesQuotesBackslashesAndEveryControlCharacter) {
  EXPECT_EQ(json_escape("plain"), "plain");
  EXPECT_EQ(json_escape("a\"b\\c"), "a\\\"b\\\\c");
  EXPECT_EQ(json_escape("line\nnext\ttab"), "line\\nnext\\ttab");
  EXPECT_EQ(json_escape(std::string("\x01\x1f\r\b\f", 5)), "\\u0001\\u001f\\u000d\\u0008\\u000c");
  EXPECT_EQ(json_escape(std::string("nul\0end", 7)), "nul\\u0000end");
  EXPECT_EQ(json_escape("caf\xc3\xa9 /"), "caf\xc3\xa9 /");  // UTF-8 and / pass as they are
}

TEST(Json, NonFiniteNumbersAreNull) {
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity(), {10}), "null");
  std::ostringstream o;
  JsonWriter(o).begin_array().value(std::nan("")).value(1.5).end_array();
  EXPECT_EQ(o.str(), "[null,1.5]");
}

TEST(Json, ShortestNumbersReadBackAsTheSameDouble) {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-310, 1e300, 123456789.123456789, 6.02214076e23, -0.0,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()}) {
    const std::string s = json_number(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
  }
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(2.0), "2");
}

TEST(Json, SignificantDigitsMatchAnOstreamAtThatPrecision) {
  for (double x : {0.1, 1.0 / 3.0, 1e10, 1e-7, 123456.7, 2.0, -17.25}) {
    for (int p : {6, 10}) {
      std::ostringstream ref;
      ref.precision(p);
      ref << x;
      EXPECT_EQ(json_number(x, {p}), ref.str()) << x << " at " << p;
    }
  }
}

TEST(Json, WriterNestsAndSeparatesMembers) {
  std::ostringstream o;
  JsonWriter w(o, {6});
  w.begin_object()
      .field("name", "a \"b\"")
      .field("n", std::int64_t{-3})
      .field("size", std::size_t{7})
      .field("x", 0.5)
      .field("ok", true)
      .key("list")
      .begin_array()
      .value(1)
      .begin_object()
      .field("k", false)
      .end_object()
      .begin_array()
      .end_array()
      .end_array()
      .key("none")
      .null()
      .key("empty")
      .begin_object()
      .end_object()
      .end_object();
  EXPECT_TRUE(w.done());
  EXPECT_EQ(o.str(),
            R"({"name":"a \"b\"","n":-3,"size":7,"x":0.5,"ok":true,"list":[1,{"k":false},[]],"none":null,"empty":{}})");
}

TEST(Json, MisuseIsALogicError) {
  std::ostringstream o;
  EXPECT_THROW(JsonWriter(o).begin_object().value(1), std::logic_error);  // a value without a key
  EXPECT_THROW(JsonWriter(o).begin_array().key("k"), std::logic_error);   // a key in an array
  EXPECT_THROW(JsonWriter(o).begin_array().end_object(), std::logic_error);
  EXPECT_THROW(JsonWriter(o).value(1).value(2), std::logic_error);  // two top-level values
}

}  // namespace
}  // namespace conisim::io
