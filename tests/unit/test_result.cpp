// slosh::Result and ErrorKind (engine/include/slosh/result.hpp): callers branch on the kind,
// users read the message.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "slosh/result.hpp"

using namespace slosh;

TEST_CASE("Result: to_string names every ErrorKind, each differently", "[result]") {
    CHECK(to_string(ErrorKind::NoDriver) == "no driver");
    CHECK(to_string(ErrorKind::NoDevice) == "no device");
    CHECK(to_string(ErrorKind::BadScene) == "bad scene");
    CHECK(to_string(ErrorKind::BadArgument) == "bad argument");
    CHECK(to_string(ErrorKind::OutOfMemory) == "out of memory");
    CHECK(to_string(ErrorKind::Io) == "i/o");
    std::set<std::string> names;
    for (ErrorKind k : {ErrorKind::NoDriver, ErrorKind::NoDevice, ErrorKind::BadScene, ErrorKind::BadArgument,
                        ErrorKind::OutOfMemory, ErrorKind::Io})
        names.insert(std::string(to_string(k)));
    CHECK(names.size() == 6);
}

TEST_CASE("Result: holds a value or a kind and a message", "[result]") {
    const Result<int> ok = 5;
    CHECK(ok);
    CHECK(ok.ok());
    CHECK(*ok == 5);
    const auto bad = Result<int>::failure(ErrorKind::Io, "out.png: cannot write");
    CHECK_FALSE(bad);
    CHECK(bad.kind() == ErrorKind::Io);
    CHECK(bad.error() == "out.png: cannot write");
    // A failure passed on to another Result type keeps its kind and message.
    const Result<std::string> passed(bad.failure_info());
    CHECK_FALSE(passed);
    CHECK(passed.kind() == ErrorKind::Io);
    CHECK(passed.error() == "out.png: cannot write");
}
