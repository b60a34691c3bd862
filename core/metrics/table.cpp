#include "metrics/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace atl::metrics {

size_t Table::column(std::string_view name) const {
    for (size_t k = 0; k < header.size(); ++k)
        if (header[k] == name) return k;
    std::string known;
    for (const auto &h : header) known += (known.empty() ? "" : ", ") + h;
    throw TableError("no column '" + std::string(name) + "'; the columns are: " + known);
}

std::string to_csv(const Table &table) {
    auto field = [](const std::string &f) {
        if (f.find_first_of(",\"\r\n") == std::string::npos) return f;
        std::string q = "\"";
        for (char c : f) q += c == '"' ? std::string("\"\"") : std::string(1, c);
        return q + "\"";
    };
    std::string out;
    auto line = [&](const std::vector<std::string> &fields) {
        for (size_t k = 0; k < fields.size(); ++k) out += (k ? "," : "") + field(fields[k]);
        out += "\n";
    };
    line(table.header);
    for (const auto &row : table.rows) line(row);
    return out;
}

Table parse_csv(std::string_view text) {
    std::vector<std::vector<std::string>> lines(1, std::vector<std::string>(1));
    bool quoted = false;
    size_t line_number = 1, quote_line = 0;
    for (size_t k = 0; k < text.size(); ++k) {
        const char c = text[k];
        auto &row = lines.back();
        if (quoted) {
            if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') row.back() += '"', ++k;
            else if (c == '"') quoted = false;
            else row.back() += c, line_number += c == '\n';
        } else if (c == '"') quoted = true, quote_line = line_number;
        else if (c == ',') row.emplace_back();
        else if (c == '\n') lines.emplace_back(1), ++line_number;
        else if (c != '\r') row.back() += c;
    }
    if (quoted) throw TableError("CSV line " + std::to_string(quote_line) + ": a quoted field is never closed");
    if (lines.back().size() == 1 && lines.back()[0].empty()) lines.pop_back(); // final newline
    if (lines.empty()) throw TableError("CSV: no header line");
    Table t;
    t.header = std::move(lines[0]);
    for (size_t k = 1; k < lines.size(); ++k) {
        if (lines[k].size() != t.header.size())
            throw TableError("CSV line " + std::to_string(k + 1) + ": " + std::to_string(lines[k].size()) +
                             " fields, but the header has " + std::to_string(t.header.size()));
        t.rows.push_back(std::move(lines[k]));
    }
    return t;
}

std::string format_number(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

Spread spread(std::vector<double> samples) {
    if (samples.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        return {nan, nan, nan};
    }
    std::sort(samples.begin(), samples.end());
    const size_t n = samples.size();
    const double median = n % 2 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
    return {median, samples.front(), samples.back()};
}

} // namespace atl::metrics
