// Test support: the known optima of tests/data/README.tsv (copied from
// shared/data with provenance), so tests compare against published answers.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace scanplan::test {

inline std::string data_path(const std::string& relative) { return std::string(SCANPLAN_TEST_DATA) + "/" + relative; }

/// file (e.g. "netlib/afiro.mps.gz") -> known optimal value, for rows whose
/// path starts with `prefix`. Values like "568.101 (568.1007)" take the
/// more precise figure in parentheses.
inline std::map<std::string, double> known_optima(const std::string& prefix) {
    std::ifstream in(data_path("README.tsv"));
    if (!in) throw std::runtime_error("cannot read tests/data/README.tsv");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream ss(line);
        std::string h;
        while (std::getline(ss, h, '\t')) header.push_back(h);
    }
    std::size_t col = 0;
    while (col < header.size() && header[col] != "known_optimal") ++col;
    std::map<std::string, double> out;
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string v;
        while (std::getline(ss, v, '\t')) f.push_back(v);
        if (f.size() <= col || f[0].rfind(prefix, 0) != 0) continue;
        std::string value = f[col];
        if (auto open = value.find('('); open != std::string::npos)
            value = value.substr(open + 1, value.find(')') - open - 1);
        out[f[0]] = std::stod(value);
    }
    return out;
}

} // namespace scanplan::test
