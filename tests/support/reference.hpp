#pragma once
// Loading the bundled reference data (tests/data; sources in tests/data/stable32/SOURCE.md).

#include <allan/io/text_series.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace allan::test {

inline std::string data_path(const std::string& name) { return std::string(ALLAN_TEST_DATA_DIR) + "/" + name; }

/// A file of examples/data (the bundled sample solutions that the demo and the tests share).
inline std::string example_data_path(const std::string& name) { return std::string(ALLAN_EXAMPLE_DATA_DIR) + "/" + name; }

/// A series of one value per line.
inline Eigen::VectorXd load_series(const std::string& name) { return io::read_text_series(data_path(name)).values[0]; }

/// One row of a Stable32 result file: AF Tau # Alpha MinSigma Sigma MaxSigma.
struct Stable32Row {
    std::int64_t m;
    double tau;
    std::int64_t n;
    int alpha;
    double lo, dev, hi;
};

inline std::vector<Stable32Row> load_stable32(const std::string& name) {
    const io::TextSeries t = io::read_text_series(data_path(name), {1, 2, 3, 4, 5, 6, 7});
    std::vector<Stable32Row> rows;
    for (Eigen::Index i = 0; i < t.rows; ++i)
        rows.push_back({static_cast<std::int64_t>(t.values[0](i)), t.values[1](i), static_cast<std::int64_t>(t.values[2](i)),
                        static_cast<int>(t.values[3](i)), t.values[4](i), t.values[5](i), t.values[6](i)});
    return rows;
}

/// The m column of a Stable32 file, for an explicit grid.
inline std::vector<std::int64_t> cluster_sizes_of(const std::vector<Stable32Row>& rows) {
    std::vector<std::int64_t> m;
    for (const auto& r : rows) m.push_back(r.m);
    return m;
}

}  // namespace allan::test
