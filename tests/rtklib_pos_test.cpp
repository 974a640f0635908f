// RTKLIB .pos reader: real files (tests/data/gnss/SOURCE.md) checked against counts taken from the
// files beforehand, against the files' raw text read independently here, and against the week/TOW the
// headers print; small texts for the forms no real file has (d'", xyz, UTC/JST, separators) and for
// every error.

#include <allan/error.hpp>
#include <allan/io/rtklib_pos.hpp>
#include <allan/parallel.hpp>

#include "support/reference.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using allan::io::parse_rtklib_pos;
using allan::io::PositionKind;
using allan::io::read_rtklib_pos;
using allan::io::RtklibFormat;
using allan::io::seconds_since_gps_epoch;
using allan::io::SolutionEpoch;
using allan::io::SolutionFile;
using allan::io::TimeSystem;

const std::string kDemo1 = "gnss/rtklib_demo1_out.pos";
// The MALIB pair is bundled with the examples (examples/data), which tests/data sits two folders below.
const std::string kPpp = "../../examples/data/madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos";
const std::string kSpp = "../../examples/data/madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos";

std::string slurp(const std::string& name) {
    std::ifstream in(allan::test::data_path(name), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string to_crlf(const std::string& lf) {
    std::string out;
    for (char c : lf) {
        if (c == '\n') out += '\r';
        out += c;
    }
    return out;
}

// An independent reading of a data row of the blank-separated degree/ENU/XYZ form: whitespace split,
// std::stod, the time from sscanf.
struct RawRow {
    std::int64_t line;
    double time;
    double a, b, c;
    int q, ns;
    double sd[6];
};

std::vector<RawRow> raw_rows(const std::string& text) {
    std::vector<RawRow> rows;
    std::istringstream in(text);
    std::string line;
    std::int64_t no = 0;
    while (std::getline(in, line)) {
        ++no;
        if (line.empty() || line[0] == '%') continue;
        std::istringstream f(line);
        std::vector<std::string> t;
        for (std::string w; f >> w;) t.push_back(w);
        RawRow r{};
        r.line = no;
        int y, mo, d, h, mi;
        double s;
        if (std::sscanf(line.c_str(), "%d/%d/%d %d:%d:%lf", &y, &mo, &d, &h, &mi, &s) == 6)
            r.time = seconds_since_gps_epoch(y, mo, d, h, mi, s);
        else
            r.time = std::stod(t[0]) * 604800.0 + std::stod(t[1]);
        r.a = std::stod(t[2]);
        r.b = std::stod(t[3]);
        r.c = std::stod(t[4]);
        r.q = std::stoi(t[5]);
        r.ns = std::stoi(t[6]);
        for (int j = 0; j < 6; ++j) r.sd[j] = std::stod(t[static_cast<std::size_t>(7 + j)]);
        rows.push_back(r);
    }
    return rows;
}

void expect_same_as_raw(const SolutionFile& f, const std::string& text) {
    const std::vector<RawRow> raw = raw_rows(text);
    ASSERT_EQ(f.epochs.size(), raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
        const SolutionEpoch& e = f.epochs[i];
        const RawRow& r = raw[i];
        ASSERT_EQ(e.line, r.line);
        ASSERT_EQ(e.time, r.time) << "line " << r.line;
        ASSERT_EQ(e.a, r.a) << "line " << r.line;
        ASSERT_EQ(e.b, r.b) << "line " << r.line;
        ASSERT_EQ(e.c, r.c) << "line " << r.line;
        ASSERT_EQ(e.quality, r.q) << "line " << r.line;
        ASSERT_EQ(e.satellites, r.ns) << "line " << r.line;
        for (std::size_t j = 0; j < 6; ++j) ASSERT_EQ(e.sd[j], r.sd[j]) << "line " << r.line << " sd " << j;
    }
}

std::map<int, int> q_counts(const SolutionFile& f) {
    std::map<int, int> m;
    for (const auto& e : f.epochs) ++m[e.quality];
    return m;
}

void expect_same_epochs(const SolutionFile& x, const SolutionFile& y) {
    ASSERT_EQ(x.epochs.size(), y.epochs.size());
    EXPECT_EQ(x.format, y.format);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.time_system, y.time_system);
    EXPECT_EQ(x.reference_geodetic, y.reference_geodetic);
    for (std::size_t i = 0; i < x.epochs.size(); ++i) {
        const SolutionEpoch& a = x.epochs[i];
        const SolutionEpoch& b = y.epochs[i];
        ASSERT_EQ(a.time, b.time);
        ASSERT_EQ(a.a, b.a);
        ASSERT_EQ(a.b, b.b);
        ASSERT_EQ(a.c, b.c);
        ASSERT_EQ(a.quality, b.quality);
        ASSERT_EQ(a.satellites, b.satellites);
        ASSERT_EQ(a.sd, b.sd);
        ASSERT_EQ(a.line, b.line);
    }
}

// A parse_error at `line`:`column` whose message contains `what`.
void expect_error(const std::string& text, std::int64_t line, std::int64_t column, const std::string& what,
                  RtklibFormat format = RtklibFormat::detect) {
    try {
        parse_rtklib_pos(text, "t.pos", format);
        ADD_FAILURE() << "no parse_error for:\n" << text;
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(e.file(), "t.pos");
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.column(), column) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
}

constexpr double kWeek = 604800.0;

// The MALIB header's title line and a row of it, for the small texts.
const std::string kLlhTitle =
    "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  "
    "sdeu(m)  sdun(m) age(s)  ratio\n";
const std::string kLlhRow =
    "2024/08/22 11:00:05.000   36.068735658  140.128353589   113.2880   6  14   2.9690   2.6978   5.7900  -0.6819  "
    "-1.2011   0.5729   0.00    2.9\n";
const std::string kTail = "   6  14   2.9690   2.6978   5.7900  -0.6819  -1.2011   0.5729   0.00    2.9\n";

// ---------------------------------------------------------------------------------------------------
// Real files

TEST(RtklibPos, Demo1EnuBaseline) {
    const SolutionFile f = read_rtklib_pos(allan::test::data_path(kDemo1));
    EXPECT_EQ(f.format, "rtklib-enu");
    EXPECT_EQ(f.kind, PositionKind::enu);
    EXPECT_EQ(f.time_system, TimeSystem::gpst);
    EXPECT_EQ(f.path, allan::test::data_path(kDemo1));
    ASSERT_EQ(f.epochs.size(), 4230u);
    const std::map<int, int> q = q_counts(f);
    EXPECT_EQ(q.size(), 2u);
    EXPECT_EQ(q.at(1), 3063);
    EXPECT_EQ(q.at(2), 1167);

    // `% ref pos   : 40.086179918-105.206044414 1575.6355`: latitude and longitude run together.
    ASSERT_TRUE(f.reference_geodetic);
    EXPECT_EQ((*f.reference_geodetic)[0], 40.086179918);
    EXPECT_EQ((*f.reference_geodetic)[1], -105.206044414);
    EXPECT_EQ((*f.reference_geodetic)[2], 1575.6355);

    // First and last rows as printed; the header's "obs start/end" give the same times as week/TOW.
    const SolutionEpoch& first = f.epochs.front();
    EXPECT_EQ(first.line, 26);
    EXPECT_EQ(first.time, 1875 * kWeek + 149097.0);
    EXPECT_EQ(first.a, -0.6970);
    EXPECT_EQ(first.b, 0.1185);
    EXPECT_EQ(first.c, -2.5211);
    EXPECT_EQ(first.quality, 2);
    EXPECT_EQ(first.satellites, 14);
    const std::array<double, 6> sd0{1.3662, 1.5742, 3.4640, -0.5676, -0.4186, -0.8436};
    EXPECT_EQ(first.sd, sd0);
    const SolutionEpoch& last = f.epochs.back();
    EXPECT_EQ(last.line, 25 + 4230);
    EXPECT_EQ(last.time, 1875 * kWeek + 153326.0);
    EXPECT_EQ(last.a, 0.2132);
    EXPECT_EQ(last.b, -0.2887);
    EXPECT_EQ(last.c, -0.0234);
    EXPECT_EQ(last.quality, 1);
    EXPECT_EQ(last.satellites, 13);
    const std::array<double, 6> sd1{0.0046, 0.0073, 0.0124, -0.0015, -0.0031, 0.0019};
    EXPECT_EQ(last.sd, sd1);

    expect_same_as_raw(f, slurp(kDemo1));
}

TEST(RtklibPos, MalibPppLlhCalendar) {
    const SolutionFile f = read_rtklib_pos(allan::test::data_path(kPpp));
    EXPECT_EQ(f.format, "rtklib-llh");
    EXPECT_EQ(f.source_format, allan::io::SolutionFormat::rtklib_llh);
    EXPECT_EQ(f.kind, PositionKind::geodetic);
    EXPECT_EQ(f.time_system, TimeSystem::gpst);
    EXPECT_FALSE(f.reference_geodetic);
    ASSERT_EQ(f.epochs.size(), 3594u);
    const std::map<int, int> q = q_counts(f);
    EXPECT_EQ(q.size(), 2u);
    EXPECT_EQ(q.at(1), 2836);
    EXPECT_EQ(q.at(6), 758);

    const SolutionEpoch& first = f.epochs.front();
    EXPECT_EQ(first.line, 24);
    EXPECT_EQ(first.time, 2328 * kWeek + 385205.0);  // 11:00:05; obs start 11:00:00 = week2328 385200.0s
    EXPECT_EQ(first.a, 36.068735658);
    EXPECT_EQ(first.b, 140.128353589);
    EXPECT_EQ(first.c, 113.2880);
    EXPECT_EQ(first.quality, 6);
    EXPECT_EQ(first.satellites, 14);
    const SolutionEpoch& last = f.epochs.back();
    EXPECT_EQ(last.time, 2328 * kWeek + 388799.0);  // obs end: week2328 388799.0s
    EXPECT_EQ(last.a, 36.068742038);
    EXPECT_EQ(last.b, 140.128346238);
    EXPECT_EQ(last.c, 112.6161);
    EXPECT_EQ(last.quality, 1);
    EXPECT_EQ(last.satellites, 20);
    EXPECT_EQ(last.sd[5], -0.0072);

    expect_same_as_raw(f, slurp(kPpp));
}

TEST(RtklibPos, MalibSppWeekTow) {
    const SolutionFile f = read_rtklib_pos(allan::test::data_path(kSpp));
    EXPECT_EQ(f.format, "rtklib-llh");
    EXPECT_EQ(f.time_system, TimeSystem::gpst);
    ASSERT_EQ(f.epochs.size(), 3600u);
    const std::map<int, int> q = q_counts(f);
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(q.at(5), 3600);

    // `2328 385200.000` is 2024/08/22 11:00:00 GPST: the two time forms give the same count.
    const SolutionEpoch& first = f.epochs.front();
    EXPECT_EQ(first.line, 9);
    EXPECT_EQ(first.time, 2328 * kWeek + 385200.0);
    EXPECT_EQ(first.time, seconds_since_gps_epoch(2024, 8, 22, 11, 0, 0.0));
    EXPECT_EQ(first.a, 36.068749578);
    EXPECT_EQ(first.b, 140.128344322);
    EXPECT_EQ(first.c, 129.0071);
    EXPECT_EQ(first.satellites, 21);
    EXPECT_EQ(f.epochs.back().time, 2328 * kWeek + 388799.0);
    EXPECT_EQ(f.epochs.back().c, 127.4208);

    // The same second in the PPP file (calendar form) has the same time.
    const SolutionFile ppp = read_rtklib_pos(allan::test::data_path(kPpp));
    EXPECT_EQ(ppp.epochs.front().time, f.epochs[5].time);

    expect_same_as_raw(f, slurp(kSpp));
}

TEST(RtklibPos, CrlfGivesTheSameResult) {
    for (const std::string& name : {kDemo1, kPpp, kSpp}) {
        const std::string lf = slurp(name);
        const SolutionFile a = parse_rtklib_pos(lf, name);
        const SolutionFile b = parse_rtklib_pos(to_crlf(lf), name);
        expect_same_epochs(a, b);
    }
}

TEST(RtklibPos, ReadFromPathEqualsParseFromMemory) {
    const SolutionFile a = read_rtklib_pos(allan::test::data_path(kSpp));
    const SolutionFile b = parse_rtklib_pos(slurp(kSpp), allan::test::data_path(kSpp));
    expect_same_epochs(a, b);
}

TEST(RtklibPos, FormatOverrideWithoutHeader) {
    // The data rows alone, the form given by the caller: same epochs as with the header.
    const std::string text = slurp(kSpp);
    std::string rows;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) rows += (l.empty() || l[0] == '%') ? "%\n" : l + "\n";
    expect_same_epochs(parse_rtklib_pos(text, "x"), parse_rtklib_pos(rows, "x", RtklibFormat::llh));

    // A named form that the column titles contradict is refused, naming both (degrees read as
    // metres would be nonsense); one that agrees is accepted; without titles the named form is taken as given.
    for (const RtklibFormat named : {RtklibFormat::enu, RtklibFormat::xyz}) {
        try {
            parse_rtklib_pos(text, "x", named);
            ADD_FAILURE() << "a latitude/longitude file read as another form";
        } catch (const allan::parse_error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(named == RtklibFormat::enu ? "format rtklib-enu was named" : "format rtklib-xyz was named"),
                      std::string::npos) << what;
            EXPECT_NE(what.find("latitude(deg) (rtklib-llh)"), std::string::npos) << what;
            EXPECT_GT(e.line(), 0) << what;
        }
    }
    EXPECT_EQ(parse_rtklib_pos(text, "x", RtklibFormat::llh).epochs.size(), 3600u);
    const SolutionFile enu = parse_rtklib_pos(rows, "x", RtklibFormat::enu);
    EXPECT_EQ(enu.format, "rtklib-enu");
    EXPECT_EQ(enu.source_format, allan::io::SolutionFormat::rtklib_enu);
    EXPECT_EQ(enu.kind, PositionKind::enu);
    EXPECT_EQ(enu.epochs.size(), 3600u);
    const SolutionFile xyz = parse_rtklib_pos(rows, "x", RtklibFormat::xyz);
    EXPECT_EQ(xyz.format, "rtklib-xyz");
    EXPECT_EQ(xyz.source_format, allan::io::SolutionFormat::rtklib_xyz);
    EXPECT_EQ(xyz.kind, PositionKind::ecef);
    EXPECT_EQ(xyz.time_system, TimeSystem::gpst);
}

// ---------------------------------------------------------------------------------------------------
// Forms no real file here has

TEST(RtklibPos, DmsLatitudeLongitude) {
    // RTKLIB outpos with degf: "%4.0f %02.0f %08.5f" twice; deg2dms puts the sign on the degrees, so
    // -0.5° is written "  -0 30 00.00000".
    const std::string text =
        "% ref pos   :  36 04 07.44837  140 07 42.07292   113.2880\n"
        "%  GPST                  latitude(d'\")   longitude(d'\")  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  "
        "sdne(m)  sdeu(m)  sdue(m) age(s)  ratio\n"
        "2024/08/22 11:00:05.000   36 04 07.44837  140 07 42.07292   113.2880" + kTail +
        "2024/08/22 11:00:06.000   -0 30 00.00000   -0 15 36.00000    10.0000" + kTail +
        "2024/08/22 11:00:07.000  -33 51 35.90000 -105 12 22.75989    -5.5000" + kTail;
    const SolutionFile f = parse_rtklib_pos(text, "dms.pos");
    EXPECT_EQ(f.format, "rtklib-llh");
    EXPECT_EQ(f.kind, PositionKind::geodetic);
    ASSERT_EQ(f.epochs.size(), 3u);
    EXPECT_NEAR(f.epochs[0].a, 36.0 + 4.0 / 60 + 7.44837 / 3600, 1e-12);
    EXPECT_NEAR(f.epochs[0].b, 140.0 + 7.0 / 60 + 42.07292 / 3600, 1e-12);
    EXPECT_EQ(f.epochs[0].c, 113.2880);
    EXPECT_EQ(f.epochs[0].quality, 6);
    EXPECT_EQ(f.epochs[0].sd[5], 0.5729);
    EXPECT_DOUBLE_EQ(f.epochs[1].a, -0.5);
    EXPECT_DOUBLE_EQ(f.epochs[1].b, -(15.0 / 60 + 36.0 / 3600));
    EXPECT_NEAR(f.epochs[2].a, -(33.0 + 51.0 / 60 + 35.9 / 3600), 1e-12);
    EXPECT_NEAR(f.epochs[2].b, -(105.0 + 12.0 / 60 + 22.75989 / 3600), 1e-12);
    EXPECT_EQ(f.epochs[2].c, -5.5);
    ASSERT_TRUE(f.reference_geodetic);
    EXPECT_NEAR((*f.reference_geodetic)[0], 36.0 + 4.0 / 60 + 7.44837 / 3600, 1e-12);
    EXPECT_NEAR((*f.reference_geodetic)[1], 140.0 + 7.0 / 60 + 42.07292 / 3600, 1e-12);
    EXPECT_EQ((*f.reference_geodetic)[2], 113.2880);

    // Without the header, with the llh override: d'" is told from the field count (17 after the time).
    std::string rows = text.substr(text.find("\n2024") + 1);
    const SolutionFile g = parse_rtklib_pos(rows, "dms.pos", RtklibFormat::llh);
    ASSERT_EQ(g.epochs.size(), 3u);
    EXPECT_DOUBLE_EQ(g.epochs[1].a, -0.5);
    EXPECT_EQ(g.epochs[2].b, f.epochs[2].b);
}

TEST(RtklibPos, XyzEcefWithXyzRefPos) {
    // GSI GEONET 0627 (TSUKUBA3), 2019-08-27 (GSI F3): X, Y, Z and its published φ, λ, h.
    const std::string text =
        "% ref pos   :  -3957235.3596   3310368.1892   3737529.6986\n"
        "% (x/y/z-ecef=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)\n"
        "%  GPST                      x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)  "
        "sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n"
        "2019/08/27 16:00:20.000  -3957235.3812   3310368.2017   3737529.7104   4  11   0.0094   0.0081   0.0090  "
        "-0.0052   0.0048  -0.0061   1.00   12.3\n";
    const SolutionFile f = parse_rtklib_pos(text, "xyz.pos");
    EXPECT_EQ(f.format, "rtklib-xyz");
    EXPECT_EQ(f.kind, PositionKind::ecef);
    ASSERT_EQ(f.epochs.size(), 1u);
    const SolutionEpoch& e = f.epochs[0];
    EXPECT_EQ(e.time, seconds_since_gps_epoch(2019, 8, 27, 16, 0, 20.0));
    EXPECT_EQ(e.a, -3957235.3812);
    EXPECT_EQ(e.b, 3310368.2017);
    EXPECT_EQ(e.c, 3737529.7104);
    EXPECT_EQ(e.quality, 4);
    EXPECT_EQ(e.satellites, 11);
    const std::array<double, 6> sd{0.0094, 0.0081, 0.0090, -0.0052, 0.0048, -0.0061};
    EXPECT_EQ(e.sd, sd);
    ASSERT_TRUE(f.reference_geodetic);
    EXPECT_NEAR((*f.reference_geodetic)[0], 36.103633693, 2e-9);
    EXPECT_NEAR((*f.reference_geodetic)[1], 140.08631873, 2e-8);
    EXPECT_NEAR((*f.reference_geodetic)[2], 69.750035, 1e-3);
}

TEST(RtklibPos, TimeSystemLabels) {
    for (const auto& [label, ts] : {std::pair<std::string, TimeSystem>{"GPST", TimeSystem::gpst},
                                    {"UTC ", TimeSystem::utc}, {"JST ", TimeSystem::jst}}) {
        std::string title = kLlhTitle;
        title.replace(3, 4, label);
        const SolutionFile f = parse_rtklib_pos(title + kLlhRow, "t.pos");
        EXPECT_EQ(f.time_system, ts) << label;
        // The label's calendar, not converted: the same count as the GPST file's.
        EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2024, 8, 22, 11, 0, 5.0));
    }
    // No title line and an override: GPST.
    EXPECT_EQ(parse_rtklib_pos(kLlhRow, "t.pos", RtklibFormat::llh).time_system, TimeSystem::gpst);
}

TEST(RtklibPos, SeparatorsAndVelocityColumns) {
    const SolutionFile ref = parse_rtklib_pos(kLlhTitle + kLlhRow, "t.pos");
    // Tab and comma, with RTKLIB's space padding inside the fields; calendar and week/TOW time.
    for (const char* sep : {"\t", ","}) {
        const std::string s(sep);
        const std::string title = "%  GPST                  latitude(deg)" + s + "longitude(deg)" + s + "height(m)" + s +
                                  "Q" + s + "ns" + s + "sdn(m)" + s + "sde(m)" + s + "sdu(m)" + s + "sdne(m)" + s +
                                  "sdeu(m)" + s + "sdun(m)" + s + "age(s)" + s + "ratio\n";
        const std::string tail = s + "  6" + s + " 14" + s + "  2.9690" + s + "  2.6978" + s + "  5.7900" + s +
                                 " -0.6819" + s + " -1.2011" + s + "  0.5729" + s + "  0.00" + s + "   2.9";
        const std::string pos = s + "  36.068735658" + s + " 140.128353589" + s + "  113.2880";
        const std::string text = title + "2024/08/22 11:00:05.000" + pos + tail + "\r\n" + "2328" + s +
                                 "385205.000" + pos + tail + "\n";
        const SolutionFile f = parse_rtklib_pos(text, "t.pos");
        ASSERT_EQ(f.epochs.size(), 2u) << "separator " << int(sep[0]);
        for (const SolutionEpoch& e : f.epochs) {
            EXPECT_EQ(e.time, ref.epochs[0].time);
            EXPECT_EQ(e.a, ref.epochs[0].a);
            EXPECT_EQ(e.b, ref.epochs[0].b);
            EXPECT_EQ(e.c, ref.epochs[0].c);
            EXPECT_EQ(e.quality, 6);
            EXPECT_EQ(e.satellites, 14);
            EXPECT_EQ(e.sd, ref.epochs[0].sd);
        }
    }
    // outvel: nine velocity columns after the ratio are accepted and ignored.
    std::string row = kLlhRow;
    row.pop_back();
    row += "   0.00123  -0.00456   0.00789  0.01000 0.02000 0.03000 0.00100 0.00200 0.00300\n";
    const SolutionFile v = parse_rtklib_pos(kLlhTitle + row, "t.pos");
    ASSERT_EQ(v.epochs.size(), 1u);
    EXPECT_EQ(v.epochs[0].a, ref.epochs[0].a);
    EXPECT_EQ(v.epochs[0].sd, ref.epochs[0].sd);
}

TEST(RtklibPos, CommentsAndBlankLinesSkippedEpochsInFileOrder) {
    const std::string text = kLlhTitle + "\n   \n% a comment\n" +
                             "2024/08/22 11:00:09.000   36.068735658  140.128353589   113.2880" + kTail + "\r\n" +
                             "2024/08/22 11:00:05.000   36.068735658  140.128353589   113.2880" + kTail;
    const SolutionFile f = parse_rtklib_pos(text, "t.pos");
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[0].line, 5);
    EXPECT_EQ(f.epochs[1].line, 7);
    EXPECT_GT(f.epochs[0].time, f.epochs[1].time);  // not sorted
}

// ---------------------------------------------------------------------------------------------------
// Errors: each at its line and column

TEST(RtklibPos, TruncatedRows) {
    // Line 2 is cut after ns: 5 fields after the time; the column is just past the last character.
    const std::string cut = "2024/08/22 11:00:05.000   36.068735658  140.128353589   113.2880   6  14";
    expect_error(kLlhTitle + cut + "\n", 2, static_cast<std::int64_t>(cut.size()) + 1, "truncated row: 5 fields");
    expect_error(kLlhTitle + cut + "   \r\n", 2, static_cast<std::int64_t>(cut.size()) + 1, "truncated row");
    expect_error(kLlhTitle + "2024/08/22\n", 2, 11, "truncated row: no complete time");
    std::string row = kLlhRow;
    row.pop_back();
    expect_error(kLlhTitle + row + "   0.1 0.2\n", 2, static_cast<std::int64_t>(row.size()) + 11,
                 "truncated velocity columns");
    const std::string nine = "   0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9";
    expect_error(kLlhTitle + row + nine + " 1.0\n", 2, static_cast<std::int64_t>(row.size() + nine.size()) + 2,
                 "unexpected field");
}

TEST(RtklibPos, GarbledNumbers) {
    // Each field garbled in turn (the row's first occurrence of `bad`), reported at its own column.
    const auto at = [](const std::string& row, const std::string& bad) {
        return static_cast<std::int64_t>(row.find(bad)) + 1;
    };
    const std::string pre = "2024/08/22 11:00:05.000   ";
    const std::string sds = "   2.9690   2.6978   5.7900  -0.6819  -1.2011   0.5729";
    struct Case {
        std::string row, bad, what;
    };
    const std::vector<Case> cases = {
        {pre + "36.0687x5658  140.128353589   113.2880" + kTail, "36.0687x5658", "garbled latitude"},
        {pre + "36.068735658  140.1283+3589   113.2880" + kTail, "140.1283+3589", "garbled longitude"},
        {pre + "36.068735658  140.128353589   1.3.2880" + kTail, "1.3.2880", "garbled height"},
        {pre + "36.068735658  140.128353589   113.2880   F  14" + sds + "   0.00    2.9\n", "F", "garbled Q"},
        {pre + "36.068735658  140.128353589   113.2880   6  1e" + sds + "   0.00    2.9\n", "1e", "garbled ns"},
        {pre + "36.068735658  140.128353589   113.2880   6  14   2.9690   2.6978   nan  -0.6819  -1.2011   0.5729"
               "   0.00    2.9\n", "nan", "garbled sd"},
        {pre + "36.068735658  140.128353589   113.2880   6  14" + sds + "   0.0-0    2.9\n", "0.0-0", "garbled age"},
        {pre + "36.068735658  140.128353589   113.2880   6  14" + sds + "   0.00    2.9.\n", "2.9.", "garbled ratio"},
        {pre + "36.068735658  140.128353589   113.2880   8  14" + sds + "   0.00    2.9\n", " 8 ", "Q '8' out of range 0..7"},
        {pre + "36.068735658  140.128353589   113.2880   6 256" + sds + "   0.00    2.9\n", "256", "ns '256' out of range"},
    };
    for (const Case& c : cases) {
        const std::int64_t col = at(c.row, c.bad) + (c.bad.front() == ' ' ? 1 : 0);
        expect_error(kLlhTitle + c.row, 2, col, c.what);
    }
    // The third line, not the second, when the second is good.
    const std::string row3 = pre + "36.068735658  140.128353589   113.2880   6  14   inf" +
                             "   2.6978   5.7900  -0.6819  -1.2011   0.5729   0.00    2.9\n";
    expect_error(kLlhTitle + kLlhRow + row3, 3, at(row3, "inf"), "garbled sd");
    // Velocity columns are numbers too.
    std::string row = kLlhRow;
    row.pop_back();
    row += "   0.00123  -0.00456   0.00789  0.01000 0.02000 0.03000 0.00100 0.0020x 0.00300\n";
    expect_error(kLlhTitle + row, 2, at(row, "0.0020x"), "garbled velocity");
}

TEST(RtklibPos, OutOfRangeTimeFields) {
    const std::string pos = "   36.068735658  140.128353589   113.2880" + kTail.substr(0, kTail.size());
    expect_error(kLlhTitle + "2024/13/22 11:00:05.000" + pos, 2, 6, "month '13' out of range 1..12");
    expect_error(kLlhTitle + "2023/02/29 11:00:05.000" + pos, 2, 9, "day '29' out of range 1..28");
    EXPECT_NO_THROW(parse_rtklib_pos(kLlhTitle + "2024/02/29 11:00:05.000" + pos, "t.pos"));  // leap year
    expect_error(kLlhTitle + "2024/08/00 11:00:05.000" + pos, 2, 9, "day '00' out of range");
    expect_error(kLlhTitle + "1979/08/22 11:00:05.000" + pos, 2, 1, "year '1979' out of range");
    expect_error(kLlhTitle + "2024/08/22 24:00:05.000" + pos, 2, 12, "hour '24' out of range 0..23");
    expect_error(kLlhTitle + "2024/08/22 11:60:05.000" + pos, 2, 15, "minute '60' out of range 0..59");
    expect_error(kLlhTitle + "2024/08/22 11:00:60.000" + pos, 2, 18, "second '60.000' out of range");
    expect_error(kLlhTitle + "2024/08/22 11:00:-5.000" + pos, 2, 18, "garbled second");
    expect_error(kLlhTitle + "2024/08 11:00:05.000" + pos, 2, 1, "garbled date");
    expect_error(kLlhTitle + "2024/08/22 11:00 " + pos, 2, 12, "garbled time of day");
    expect_error(kLlhTitle + "2024/0x/22 11:00:05.000" + pos, 2, 6, "garbled month");
    expect_error(kLlhTitle + "2328 604800.000" + pos, 2, 6, "time of week '604800.000' out of range");
    expect_error(kLlhTitle + "3001 0.000" + pos, 2, 1, "GPS week '3001' out of range 0..3000");
    expect_error(kLlhTitle + "-1 0.000" + pos, 2, 1, "garbled GPS week");
    expect_error(kLlhTitle + "2328.5 0.000" + pos, 2, 1, "garbled GPS week");
}

TEST(RtklibPos, LatitudeAndDmsRanges) {
    const std::string t = "2024/08/22 11:00:05.000   ";
    expect_error(kLlhTitle + t + "90.000000001  140.128353589   113.2880" + kTail, 2, 27, "latitude '90.000000001' beyond ±90");
    expect_error(kLlhTitle + t + "-91.00000000  140.128353589   113.2880" + kTail, 2, 27, "beyond ±90");
    expect_error(kLlhTitle + t + "36.068735658  400.000000000   113.2880" + kTail, 2, 41, "longitude");
    EXPECT_NO_THROW(parse_rtklib_pos(kLlhTitle + t + "-90.00000000  -180.00000000   113.2880" + kTail, "t.pos"));

    const std::string dms = "%  GPST                  latitude(d'\")   longitude(d'\")  height(m) ...\n";
    expect_error(dms + t + "91 00 00.00000  140 07 42.07292   113.2880" + kTail, 2, 27, "latitude '91' 00 00.00000 beyond");
    expect_error(dms + t + "90 00 00.00001  140 07 42.07292   113.2880" + kTail, 2, 27, "beyond ±90");
    expect_error(dms + t + "36 60 07.44837  140 07 42.07292   113.2880" + kTail, 2, 30, "minutes '60' out of range");
    expect_error(dms + t + "36 04 60.00000  140 07 42.07292   113.2880" + kTail, 2, 33, "seconds '60.00000' out of range");
    expect_error(dms + t + "36 -4 07.44837  140 07 42.07292   113.2880" + kTail, 2, 30, "minutes '-4'");
    expect_error(dms + t + "36.5 04 07.44837  140 07 42.07292   113.2880" + kTail, 2, 27, "not whole");
}

TEST(RtklibPos, NoEpochsAndNoFormat) {
    expect_error("", 0, 0, "no solution epochs");
    expect_error(kLlhTitle + "\n% only comments\n", 0, 0, "no solution epochs");
    expect_error("% program   : RTKLIB ver.2.4.3\n", 0, 0, "no solution epochs", RtklibFormat::llh);
    // A header naming no known form, detection asked: at the first data row.
    expect_error("% program   : RTKLIB ver.2.4.3\n%  GPST  lat lon\n" + kLlhRow, 3, 0, "before any column-title line");
    expect_error(kLlhRow, 1, 0, "give the format explicitly");
    // The same rows with the form given are fine.
    EXPECT_EQ(parse_rtklib_pos(kLlhRow, "t.pos", RtklibFormat::llh).epochs.size(), 1u);
    // A GSI F-format file (RTKLIB's SOLF_GSIF) is named as such.
    expect_error("+SITE/INF\n ID           960627\n-SITE/INF\n", 1, 1, "GSI F-format");
}

TEST(RtklibPos, BinaryFileAndUnreadablePath) {
    std::string bin = kLlhTitle + kLlhRow;
    bin.insert(bin.size() - 10, 1, '\0');
    expect_error(bin, 2, 0, "binary");
    EXPECT_THROW(read_rtklib_pos(allan::test::data_path("gnss/no_such_file.pos")), allan::parse_error);
}

TEST(RtklibPos, HeaderErrors) {
    // Unknown time-system label.
    std::string title = kLlhTitle;
    title.replace(3, 4, "GLST");
    expect_error(title + kLlhRow, 1, 4, "unknown time system 'GLST'");
    // A second title line that contradicts the first (concatenated files).
    std::string utc = kLlhTitle;
    utc.replace(3, 4, "UTC ");
    expect_error(kLlhTitle + kLlhRow + utc + kLlhRow, 3, 26, "differ from those of line 1");
    const std::string enu = "%  GPST                  e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns\n";
    expect_error(kLlhTitle + kLlhRow + enu + kLlhRow, 3, 26, "e-baseline(m)");
    EXPECT_EQ(parse_rtklib_pos(kLlhTitle + kLlhRow + kLlhTitle + kLlhRow, "t.pos").epochs.size(), 2u);
    // A separator that would cut numbers apart.
    expect_error("%  GPST  latitude(deg).longitude(deg)\n" + kLlhRow, 1, 10, "unusable separator '.'");
    // Ref pos: the wrong count of numbers, a garbled number, two that disagree. An empty one is none.
    expect_error("% ref pos   : 36.0 140.0\n" + kLlhTitle + kLlhRow, 1, 15, "ref pos has 2 numbers");
    expect_error("% ref pos   : 36.0 140.0 x5\n" + kLlhTitle + kLlhRow, 1, 26, "garbled number in ref pos");
    expect_error("% ref pos   : 96.0 140.0 5\n" + kLlhTitle + kLlhRow, 1, 15, "latitude '96.0' beyond");
    expect_error("% ref pos   : 36.0 140.0 5\n% ref pos : 36.0 140.0 6\n" + kLlhTitle + kLlhRow, 2, 13,
                 "ref pos differs from that of line 1");
    EXPECT_FALSE(parse_rtklib_pos("% ref pos   :\n" + kLlhTitle + kLlhRow, "t.pos").reference_geodetic);
    // Comma separator: an empty field.
    const std::string comma = "%  GPST  latitude(deg),longitude(deg),height(m),Q,ns,sdn(m),sde(m),sdu(m),sdne(m),sdeu(m),sdun(m),age(s),ratio\n";
    expect_error(comma + "2024/08/22 11:00:05.000,36.0,,113.2,6,14,1,1,1,0,0,0,0,0\n", 2, 30, "empty field");
    expect_error(comma + "2024/08/22 11:00:05.000,36.0,140.0,113.2,6,14,1,1,1,0,0,0,0,\n", 2, 61, "empty field");
    EXPECT_EQ(parse_rtklib_pos(comma + "2024/08/22 11:00:05.000,36.0,140.0,113.2,6,14,1,1,1,0,0,0,0,0\n", "t.pos")
                  .epochs.size(),
              1u);
}


// A file of several MiB is parsed in chunks on the library's threads (rtklib_pos.cpp): every row as the
// independent reading gives it, with its line number, for 1 and 2 threads; a bad file's error is the first
// one in file order, wherever the chunks fall.
std::string large_llh_file(int rows) {
    std::string text = "% program   : RTKLIB ver.2.4.3\n% ref pos   : 36.0687 140.1283 112.6\n" + kLlhTitle;
    char row[256];
    for (int i = 0; i < rows; ++i) {
        std::snprintf(row, sizeof row, "2024/08/%02d %02d:%02d:%02d.000   %.9f  %.9f  %9.4f   %d  %2d", 1 + i / 86400,
                      i / 3600 % 24, i / 60 % 60, i % 60, 36.0 + 1e-9 * (i % 977), 140.0 + 1e-9 * (i % 1013), 110.0 + 1e-4 * (i % 499),
                      1 + i % 6, 5 + i % 20);
        text += row;
        text += kTail.substr(10);  // the sd, age and ratio columns
        if (i % 9973 == 5000) text += "% a comment inside the data\n";
        if (i % 7919 == 100) text += "\n";
    }
    return text;
}

TEST(RtklibPos, LargeFileInChunksEqualsTheRawReading) {
    const std::string text = large_llh_file(60000);
    ASSERT_GT(text.size(), std::size_t{6} << 20);
    const SolutionFile two = [&] {
        const allan::ScopedThreads threads(2);
        return parse_rtklib_pos(text, "big.pos");
    }();
    expect_same_as_raw(two, text);
    const allan::ScopedThreads one(1);
    expect_same_epochs(parse_rtklib_pos(text, "big.pos"), two);
    ASSERT_TRUE(two.reference_geodetic);
    EXPECT_EQ((*two.reference_geodetic)[0], 36.0687);
}

TEST(RtklibPos, LargeFileReportsItsFirstError) {
    const std::string good = large_llh_file(60000);
    const allan::ScopedThreads threads(2);
    const auto line_at = [](const std::string& text, std::size_t at) {
        return 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    };
    // A garbled height late in the file and a bad Q further on: the height's error, at its line and column.
    std::string text = good;
    const std::size_t late = text.find("2024/08/01 15:00:00.000");
    const std::size_t later = text.find("2024/08/01 16:00:00.000");
    ASSERT_NE(late, std::string::npos);
    ASSERT_NE(later, std::string::npos);
    text[later + 67] = '9';  // Q 9: out of range
    text[late + 58] = 'x';   // the height 11x.xxxx
    expect_error(text, line_at(text, late), 57, "garbled height");
    // A ref pos that differs, late in the file: its line; after a bad row, the row's error still comes first.
    std::string ref = good;
    ref.insert(later, "% ref pos   : 36.0 140.0 1\n");
    expect_error(ref, line_at(ref, later), 15, "ref pos differs from that of line 2");
    ref[late + 58] = 'x';
    expect_error(ref, line_at(ref, late), 57, "garbled height");
}

}  // namespace
