#include <allan/io/results.hpp>

#include "json_pieces.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <ostream>
#include <system_error>

namespace allan::io {

namespace {

// x with 17 significant digits (reads back exactly), or nothing for NaN and ±∞ (an empty CSV field).
std::string csv_number(double x) {
    if (!std::isfinite(x)) return "";
    char text[32];
    const std::to_chars_result r = std::to_chars(text, text + sizeof text, x, std::chars_format::general, 17);
    return std::string(text, r.ptr);
}

}  // namespace

std::string to_json(const Curve& curve, const std::string& name) {
    const nlohmann::json out = {{"name", name},
                                {"stat", to_string(curve.stat)},
                                {"kind", to_string(curve.kind)},
                                {"tau0", curve.tau0},
                                {"confidence", curve.confidence},
                                {"samples", curve.samples},
                                {"gaps", curve.gaps},
                                {"points", json::curve_points_json(curve)}};
    return out.dump();
}

std::string to_json(const FitResult& fit, const Curve& curve, const std::string& name) {
    return json::fit_json(name, curve, fit).dump();
}

std::string to_json(const Psd& psd) { return json::psd_points_json(psd, std::nullopt, psd.tau0).dump(); }

void write_csv(std::ostream& out, const Curve& curve) {
    out << "m,tau,dev,avar,n,alpha,alpha_method,edf,ci_lo,ci_hi,eq2_error\n";
    for (const CurvePoint& p : curve) {
        const bool identified = p.alpha_method != NoiseIdMethod::none;
        out << p.m << ',' << csv_number(p.tau) << ',' << csv_number(p.dev()) << ',' << csv_number(p.avar) << ','
            << p.n << ',' << (identified ? std::to_string(p.alpha) : "") << ',' << to_string(p.alpha_method) << ','
            << csv_number(p.edf) << ',' << csv_number(p.ci_lo) << ',' << csv_number(p.ci_hi) << ','
            << csv_number(p.eq2_error) << '\n';
    }
}

void write_csv(std::ostream& out, const FitResult& fit, const Curve& curve) {
    out << "m,tau,dev,edf,model_dev,ratio,inside95\n";
    for (std::size_t k = 0; k < curve.size(); ++k) {
        const CurvePoint& p = curve[k];
        const PointVerdict* v = json::verdict_at(fit, curve, k);  // the same values as to_json's points
        out << p.m << ',' << csv_number(p.tau) << ',' << csv_number(p.dev()) << ',' << csv_number(p.edf) << ','
            << csv_number(json::model_dev_at(fit, curve, k)) << ',' << (v ? csv_number(v->ratio) : "") << ','
            << (v ? (v->inside ? "true" : "false") : "") << '\n';
    }
}

}  // namespace allan::io
