#include "graph/resource_names.hpp"

#include <algorithm>
#include <iterator>

namespace atl::graph {

namespace {

size_t edit_distance(const std::string &a, const std::string &b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            const size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

} // namespace

std::string UnknownName::message() const {
    std::string out = "pass '" + pass + "' of plugin '" + owner + "' " + use + " '" + name +
                      "', which no loaded plugin declares and is not a well-known resource";
    if (nearest.empty()) return out + "; declare it with add_resource or check its spelling";
    out += "; did you mean ";
    for (size_t k = 0; k < nearest.size(); ++k) out += (k ? " or '" : "'") + nearest[k] + "'";
    return out + "?";
}

std::vector<UnknownName> unknown_names(const std::vector<PassInfo> &passes, const std::set<std::string> &declared) {
    std::set<std::string> known(declared);
    known.insert(std::begin(k_well_known_resources), std::end(k_well_known_resources));
    std::vector<UnknownName> out;
    auto check = [&](const PassInfo &p, const std::vector<std::string> &names, const char *use, bool optional) {
        for (const auto &name : names) {
            if (known.count(name)) continue;
            UnknownName u{p.name, p.owner, name, use, {}, optional};
            // A third of the name's length in edits, at least one: close enough to be a typo.
            const size_t limit = std::max<size_t>(1, name.size() / 3);
            std::vector<std::pair<size_t, std::string>> scored;
            for (const auto &k : known)
                if (const size_t d = edit_distance(name, k); d <= limit) scored.emplace_back(d, k);
            std::sort(scored.begin(), scored.end());
            for (size_t k = 0; k < scored.size() && k < 3; ++k) u.nearest.push_back(scored[k].second);
            out.push_back(std::move(u));
        }
    };
    for (const auto &p : passes) {
        check(p, p.reads, "reads", false);
        check(p, p.writes, "writes", false);
        check(p, p.optional_reads, "optionally reads", true);
    }
    return out;
}

} // namespace atl::graph
