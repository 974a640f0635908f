// Definitions of <allan/io/imu_config.hpp>.

#include <allan/io/imu_config.hpp>

#include <cmath>
#include <cstdio>

namespace allan::io {

namespace {

std::string g6(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

// "key: value" padded to the comment column, then "# comment".
std::string entry(const std::string& indent, const std::string& key, const std::string& value, const std::string& comment) {
    std::string line = indent + key + ": " + value;
    if (!comment.empty()) {
        line.resize(std::max<std::size_t>(line.size() + 1, 42), ' ');
        line += "# " + comment;
    }
    return line + "\n";
}

std::string walk_comment(const char* unit, bool bounded) {
    return std::string(unit) + (bounded ? "  upper bound: the log does not show the walk" : "");
}

std::string noise_entries(const KalibrNoise& k, const std::string& indent) {
    return entry(indent, "accelerometer_noise_density", g6(k.accelerometer_noise_density), "[ m / s^2 / sqrt(Hz) ]") +
           entry(indent, "accelerometer_random_walk", g6(k.accelerometer_random_walk), walk_comment("[ m / s^3 / sqrt(Hz) ]", k.accelerometer_walk_bounded)) +
           entry(indent, "gyroscope_noise_density", g6(k.gyroscope_noise_density), "[ rad / s / sqrt(Hz) ]") +
           entry(indent, "gyroscope_random_walk", g6(k.gyroscope_random_walk), walk_comment("[ rad / s^2 / sqrt(Hz) ]", k.gyroscope_walk_bounded));
}

std::string comment_block(const std::vector<std::string>& comments, const KalibrNoise& k) {
    std::string out;
    for (const std::string& c : comments) out += "# " + c + "\n";
    for (const std::string& c : kalibr_comments(k)) out += "# " + c + "\n";
    return out;
}

}  // namespace

std::vector<std::string> kalibr_comments(const KalibrNoise& k) {
    const double dt = 1.0 / k.update_rate, root = std::sqrt(dt);
    std::vector<std::string> out;
    out.push_back(std::string("continuous-time values, ") + (k.policy == AxisPolicy::worst ? "the worst" : "the mean") +
                  " of the three axes of each sensor, multiplied by " + g6(k.inflate) + " (--inflate)");
    out.push_back("discrete at dt = " + g6(dt) + " s (sigma_d = sigma_c / sqrt(dt), sigma_bd = sigma_bc * sqrt(dt)):");
    out.push_back("  accelerometer noise " + g6(k.accelerometer_noise_density / root) + " m/s^2, bias random walk " +
                  g6(k.accelerometer_random_walk * root) + " m/s^2 per step");
    out.push_back("  gyroscope noise " + g6(k.gyroscope_noise_density / root) + " rad/s, bias random walk " +
                  g6(k.gyroscope_random_walk * root) + " rad/s per step");
    return out;
}

std::string kalibr_yaml(const KalibrNoise& k, const std::string& rostopic, const std::vector<std::string>& comments) {
    return comment_block(comments, k) + "\n" + noise_entries(k, "") + entry("", "rostopic", rostopic, "the IMU's ROS topic") +
           entry("", "update_rate", g6(k.update_rate), "[ Hz ] (for the discretisation of the values above)");
}

std::string openvins_yaml(const KalibrNoise& k, const std::string& rostopic, const std::vector<std::string>& comments) {
    const std::string identity4 = "    - [1.0, 0.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0, 0.0]\n    - [0.0, 0.0, 1.0, 0.0]\n    - [0.0, 0.0, 0.0, 1.0]\n";
    const std::string identity3 = "    - [1.0, 0.0, 0.0]\n    - [0.0, 1.0, 0.0]\n    - [0.0, 0.0, 1.0]\n";
    const std::string zero3 = "    - [0.0, 0.0, 0.0]\n    - [0.0, 0.0, 0.0]\n    - [0.0, 0.0, 0.0]\n";
    return "%YAML:1.0\n\n" + comment_block(comments, k) + "\nimu0:\n  T_i_b:\n" + identity4 + noise_entries(k, "  ") +
           entry("  ", "rostopic", rostopic, "") + entry("  ", "time_offset", "0.0", "") + entry("  ", "update_rate", g6(k.update_rate), "[ Hz ]") +
           "  model: \"kalibr\"\n  Tw:\n" + identity3 + "  R_IMUtoGYRO:\n" + identity3 + "  Ta:\n" + identity3 + "  R_IMUtoACC:\n" +
           identity3 + "  Tg:\n" + zero3;
}

}  // namespace allan::io
