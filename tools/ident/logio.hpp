// LCM logs: reading the executive's joint-state channel, writing synthetic logs.
#ifndef IRB140_IDENT_LOGIO_HPP
#define IRB140_IDENT_LOGIO_HPP

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ident {

using Vec6 = std::array<double, 6>;

// One joint_state_t per control cycle, in log order.
struct Series {
    std::vector<int64_t> cycle;
    std::vector<double> t;            // s, from utime, relative to the first sample
    std::vector<Vec6> q, qd, current, torque;
    std::vector<unsigned> stale;      // bit i: fresh[i] was false
    double period = 0.0;              // s: 1/rate, or the median utime spacing
    double log_rate = 0.0;            // Hz, the executive's loop rate (IRB140_LOOP_STATS), 0 if absent
    std::string time_base;            // "cycle" (cycle/rate) or "utime"
};

// Read every irb140_msg_joint_state_t on `channel`. Returns false with `err` naming what
// is wrong: unreadable file, no such channel (lists those present), undecodable message.
// Time: cycle/rate with `rate` (Hz) > 0, else the rate the executive logged on
// IRB140_LOOP_STATS, else (logs without it, e.g. synthetic ones) the messages' utime.
bool read_joint_states(const std::string &path, const std::string &channel, Series &out,
                       std::string &err, double rate = 0.0);

// Check a series for identification: at least `min_seconds` long, no gaps (cycle numbers
// consecutive, no stale feedback), every number finite. False with `err` on the first problem.
bool check_series(const Series &s, double min_seconds, std::string &err);

// Writes joint_state_t messages (utime = t in µs, cycle = k) to a new log.
class LogWriter {
public:
    LogWriter() = default;
    ~LogWriter();
    bool open(const std::string &path, std::string &err);
    bool write(const std::string &channel, int64_t cycle, double t, const Vec6 &q, const Vec6 &qd,
               const Vec6 &current, const Vec6 &torque, std::string &err);
    bool close(std::string &err);

private:
    void *log_ = nullptr;
};

} // namespace ident
#endif
