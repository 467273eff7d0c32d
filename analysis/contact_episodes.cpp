#include "analysis/contact_episodes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/types.h"

namespace lwr {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool isContactEvent(const RunEvent& e) {
  return e.kind == "contact_onset" || e.kind == "contact_peak" || e.kind == "contact_loss" ||
         e.kind == "contact_open_at_end";
}

bool validLink(int index) { return index >= 1 && index <= kNumJoints; }

// The contact events of the run on links 1..7, in time order (stable: the
// recorded order breaks ties).
std::vector<RunEvent> contactEventsInOrder(const RunResult& run) {
  std::vector<RunEvent> events;
  for (const RunEvent& e : run.events)
    if (isContactEvent(e) && validLink(e.index)) events.push_back(e);
  std::stable_sort(events.begin(), events.end(), [](const RunEvent& a, const RunEvent& b) { return a.t_s < b.t_s; });
  return events;
}

double runStart(const RunResult& run) { return run.t.empty() ? 0.0 : run.t.front(); }

double runEnd(const RunResult& run, const std::vector<RunEvent>& events) {
  double end = run.t.empty() ? 0.0 : run.t.back();
  for (const RunEvent& e : events) end = std::max(end, e.t_s);
  return end;
}

// Keeps the larger of the peak so far and (f, t); a NaN force sticks.
void raisePeak(LinkContactSpan& c, double f, double t) {
  if (std::isnan(c.peak_force_N)) return;
  if (std::isnan(f)) {
    c.peak_force_N = kNaN;
    c.peak_time_s = kNaN;
  } else if (f > c.peak_force_N) {
    c.peak_force_N = f;
    c.peak_time_s = t;
  }
}

// Pairs onsets with losses per link (rules in the header); values are used
// only when the run's events carry them.
std::vector<LinkContactSpan> contactsFromEvents(const RunResult& run, const std::vector<RunEvent>& events, bool values) {
  std::vector<LinkContactSpan> out;
  std::array<std::ptrdiff_t, kNumJoints> open;
  open.fill(-1);
  for (const RunEvent& e : events) {
    const std::size_t j = static_cast<std::size_t>(e.index - 1);
    if (e.kind == "contact_onset") {
      if (open[j] >= 0) continue;  // already touching: a repeated onset adds nothing
      LinkContactSpan c;
      c.link = e.index;
      c.onset_s = e.t_s;
      if (values) c.onset_normal_speed_m_per_s = e.value;
      open[j] = static_cast<std::ptrdiff_t>(out.size());
      out.push_back(c);
    } else if (e.kind == "contact_peak") {
      if (open[j] >= 0 && values) raisePeak(out[static_cast<std::size_t>(open[j])], e.value, e.t_s);
    } else {  // contact_loss, contact_open_at_end
      if (open[j] < 0) {  // touching since the start, no onset recorded
        LinkContactSpan c;
        c.link = e.index;
        c.onset_s = runStart(run);
        open[j] = static_cast<std::ptrdiff_t>(out.size());
        out.push_back(c);
      }
      LinkContactSpan& c = out[static_cast<std::size_t>(open[j])];
      c.loss_s = e.t_s;
      c.open_at_end = e.kind == "contact_open_at_end";
      if (values) c.impulse_Ns = e.value;
      open[j] = -1;
    }
  }
  const double end = runEnd(run, events);
  for (const std::ptrdiff_t i : open) {
    if (i < 0) continue;
    out[static_cast<std::size_t>(i)].loss_s = end;
    out[static_cast<std::size_t>(i)].open_at_end = true;
  }
  return out;
}

// Each maximal run of ticks with penetration > 0 on a link (the fallback).
std::vector<LinkContactSpan> contactsFromRows(const RunResult& run) {
  std::vector<LinkContactSpan> out;
  const std::size_t n = run.numTicks();
  for (int j = 0; j < kNumJoints; ++j) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!(run.penetration[k][j] > 0.0)) continue;
      LinkContactSpan c;
      c.link = j + 1;
      c.onset_s = run.t[k];
      while (k < n && run.penetration[k][j] > 0.0) ++k;
      c.open_at_end = k == n;
      c.loss_s = c.open_at_end ? run.t.back() : run.t[k];
      out.push_back(c);
    }
  }
  return out;
}

// Folds the rows inside c into its peak, first_tick and (without values) its
// onset speed. Returns whether c counts (the load rule of the header).
bool addRows(const RunResult& run, bool values, LinkContactSpan& c) {
  const std::size_t n = run.numTicks();
  const int j = c.link - 1;
  const bool have_forces = run.contact_force.size() == n;
  const bool have_penetration = run.penetration.size() == n;
  if (!have_forces && !values) c.peak_force_N = kNaN;  // nothing can bound the force
  bool rows_inside = false, active = false;
  auto k = static_cast<std::size_t>(std::lower_bound(run.t.begin(), run.t.end(), c.onset_s) - run.t.begin());
  for (; k < n && (run.t[k] < c.loss_s || (c.open_at_end && run.t[k] <= c.loss_s)); ++k) {
    rows_inside = true;
    if (have_forces) {
      const double f = run.contact_force[k][static_cast<std::size_t>(j)].norm();
      active = active || f > 0.0;
      raisePeak(c, f, run.t[k]);
    }
    if (have_penetration && run.penetration[k][j] > 0.0) {
      active = true;
      if (c.first_tick == LinkContactSpan::kNoTick) c.first_tick = k;
    }
  }
  if (!values && c.first_tick != LinkContactSpan::kNoTick && run.penetration_rate.size() == n)
    c.onset_normal_speed_m_per_s = run.penetration_rate[c.first_tick][j];
  const bool loaded = active || !(c.peak_force_N <= 0.0) || c.impulse_Ns > 0.0;  // NaN peak: cannot exclude
  return loaded || (!values && !rows_inside);
}

// Whether c's peak beats best's: larger, or NaN (a NaN peak, once chosen, stays).
bool beats(const LinkContactSpan& c, const LinkContactSpan* best) {
  if (best == nullptr) return true;
  if (std::isnan(best->peak_force_N)) return false;
  return std::isnan(c.peak_force_N) || c.peak_force_N > best->peak_force_N;
}

// The episode's peak, its link contact (ties: the earliest onset), and the sums.
void describeEpisode(ContactEpisode& e) {
  const LinkContactSpan* peak = nullptr;
  e.impulse_Ns = 0.0;
  for (const LinkContactSpan& c : e.contacts) {
    e.links_mask |= 1u << (c.link - 1);
    e.impulse_Ns += c.impulse_Ns;  // NaN when one is missing
    if (beats(c, peak)) peak = &c;
  }
  e.peak_force_N = peak->peak_force_N;
  e.peak_time_s = peak->peak_time_s;
  e.peak_link = peak->link;
  e.onset_normal_speed_m_per_s = peak->onset_normal_speed_m_per_s;
  e.peak_link_first_tick = peak->first_tick;
}

}  // namespace

bool contactEventsCarryValues(const RunResult& run) {
  return std::any_of(run.events.begin(), run.events.end(), [](const RunEvent& e) {
    return isContactEvent(e) && (e.kind == "contact_peak" || e.value != 0.0);
  });
}

bool contactKnown(const RunResult& run) {
  return std::any_of(run.events.begin(), run.events.end(), isContactEvent) ||
         run.penetration.size() == run.numTicks();
}

std::vector<LinkContactSpan> linkContacts(const RunResult& run) {
  const std::vector<RunEvent> events = contactEventsInOrder(run);
  const bool values = contactEventsCarryValues(run);
  std::vector<LinkContactSpan> raw;
  if (!events.empty())
    raw = contactsFromEvents(run, events, values);
  else if (run.penetration.size() == run.numTicks())
    raw = contactsFromRows(run);
  std::vector<LinkContactSpan> counted;
  for (LinkContactSpan& c : raw)
    if (addRows(run, values, c)) counted.push_back(c);
  std::stable_sort(counted.begin(), counted.end(), [](const LinkContactSpan& a, const LinkContactSpan& b) {
    return a.onset_s < b.onset_s || (a.onset_s == b.onset_s && a.link < b.link);
  });
  return counted;
}

std::vector<ContactEpisode> contactEpisodes(const std::vector<LinkContactSpan>& contacts, double merge_gap_s) {
  std::vector<ContactEpisode> episodes;
  for (const LinkContactSpan& c : contacts) {
    // Overlapping or touching contacts are one episode even with no merge gap.
    ContactEpisode* last = episodes.empty() ? nullptr : &episodes.back();
    if (last != nullptr && (c.onset_s <= last->loss_s || c.onset_s - last->loss_s < merge_gap_s)) {
      last->loss_s = std::max(last->loss_s, c.loss_s);
      last->open_at_end = last->open_at_end || c.open_at_end;
      last->contacts.push_back(c);
      continue;
    }
    ContactEpisode e;
    e.onset_s = c.onset_s;
    e.loss_s = c.loss_s;
    e.open_at_end = c.open_at_end;
    e.contacts.push_back(c);
    episodes.push_back(e);
  }
  for (ContactEpisode& e : episodes) describeEpisode(e);
  return episodes;
}

std::vector<ContactEpisode> contactEpisodes(const RunResult& run, double merge_gap_s) {
  return contactEpisodes(linkContacts(run), merge_gap_s);
}

unsigned linksHitMask(const RunResult& run) {
  unsigned mask = 0;
  for (const LinkContactSpan& c : linkContacts(run)) mask |= 1u << (c.link - 1);
  return mask;
}

std::string linksHitString(const RunResult& run) {
  const unsigned mask = linksHitMask(run);
  std::string s;
  for (int j = 0; j < kNumJoints; ++j) {
    if ((mask & (1u << j)) == 0) continue;
    if (!s.empty()) s += ',';
    s += std::to_string(j + 1);
  }
  return s;
}

}  // namespace lwr
