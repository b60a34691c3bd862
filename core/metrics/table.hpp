// A table of strings written and read as CSV (RFC 4180: a field holding a comma, a quote or a
// line break is quoted, quotes doubled), and the number format the harness writes into it.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace atl::metrics {

class TableError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Table {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows; // each as long as header

    // Index of a header name; TableError listing the columns when absent.
    size_t column(std::string_view name) const;
    const std::string &at(size_t row, std::string_view name) const { return rows.at(row).at(column(name)); }
};

std::string to_csv(const Table &table);
// Throws TableError with the line number for an unterminated quote or a row whose field count
// differs from the header's.
Table parse_csv(std::string_view text);

// Up to 6 significant digits; "inf", "-inf" and "nan" for the non-finite values, which both
// strtod and gnuplot read back.
std::string format_number(double value);

// Median (mean of the middle two for an even count), min and max; all NaN for no samples.
struct Spread {
    double median = 0, min = 0, max = 0;
};
Spread spread(std::vector<double> samples);

} // namespace atl::metrics
