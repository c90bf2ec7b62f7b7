// The doctest main of both test executables, which fails when a --test-case filter
// matches no test case (CTest runs one name per test: a name it cannot pass whole would pass empty).
#pragma once

#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>

namespace scanplan_tests {

/// Counts the test cases started (a listener: the chosen reporter still prints).
inline int test_cases_started = 0;

struct counting_listener : doctest::IReporter {
    explicit counting_listener(const doctest::ContextOptions&) {}
    void report_query(const doctest::QueryData&) override {}
    void test_run_start() override {}
    void test_run_end(const doctest::TestRunStats&) override {}
    void test_case_start(const doctest::TestCaseData&) override { ++test_cases_started; }
    void test_case_reenter(const doctest::TestCaseData&) override {}
    void test_case_end(const doctest::CurrentTestCaseStats&) override {}
    void test_case_exception(const doctest::TestCaseException&) override {}
    void subcase_start(const doctest::SubcaseSignature&) override {}
    void subcase_end() override {}
    void log_assert(const doctest::AssertData&) override {}
    void log_message(const doctest::MessageData&) override {}
    void test_case_skipped(const doctest::TestCaseData&) override {}
};

} // namespace scanplan_tests

REGISTER_LISTENER("scanplan_count", 1, scanplan_tests::counting_listener);

/// doctest's run; exit code 1 when the command line names test cases (--test-case / -tc) and
/// none matches: a test name holding ';' (a CMake list separator) reached CTest cut in two, so
/// each half ran nothing and passed.
int main(int argc, char** argv) {
    doctest::Context context(argc, argv);
    const int status = context.run();
    if (context.shouldExit()) return status;
    bool named = false;
    for (int k = 1; k < argc; ++k)
        if (std::strncmp(argv[k], "--test-case=", 12) == 0 || std::strncmp(argv[k], "-tc=", 4) == 0) named = true;
    if (named && scanplan_tests::test_cases_started == 0) {
        std::fprintf(stderr, "no test case matches the --test-case filter: nothing ran\n");
        return 1;
    }
    return status;
}
