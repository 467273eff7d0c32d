// Contact episodes and the contact metrics from hand-built contact events
// (analysis/contact_episodes.h): localised onset/loss times, peak and impulse
// values, with rows as lower bounds. Every expected number follows from the
// events and rows written in the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/contact_episodes.h"
#include "analysis/metrics.h"
#include "tests/analysis/synthetic_run.h"

namespace lwr {
namespace {

using test::metric;
using test::quietRun;
using test::testContext;
using test::touch;

constexpr double kPi = 3.14159265358979323846;

void event(RunResult& run, double t, const std::string& kind, int link, double value) {
  run.events.push_back({t, kind, link, value});
}

// A stiff impact (1e12 N/m) on link 4 that begins and ends between ticks 273
// and 274: a half-sine force of 7 kN over 13 µs, so its impulse is
// 2 F T / π. No row is in contact.
constexpr double kOnset = 0.273886, kDuration = 13e-6, kPeak = 7000.0, kSpeed = 0.38;
const double kImpulse = 2.0 * kPeak * kDuration / kPi;

RunResult subTickRun(bool with_values) {
  RunResult run = quietRun(600);
  const double v = with_values ? 1.0 : 0.0;
  event(run, kOnset, "contact_onset", 4, v * kSpeed);
  if (with_values) event(run, kOnset + 0.5 * kDuration, "contact_peak", 4, kPeak);
  event(run, kOnset + kDuration, "contact_loss", 4, v * kImpulse);
  event(run, 0.274, "mode_reacting", 2, 3.5);  // not a contact event
  return run;
}

TEST(ContactEvents, AContactShorterThanATickGivesItsPeakLinkAndImpulse) {
  const RunResult run = subTickRun(true);
  ASSERT_EQ(run.penetration[273].maxCoeff(), 0.0);  // the rows see nothing
  ASSERT_EQ(run.penetration[274].maxCoeff(), 0.0);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "peak_contact_force_N"), kPeak);
  EXPECT_EQ(metric(m, "peak_contact_link"), 4.0);
  EXPECT_EQ(metric(m, "peak_contact_time_s"), kOnset + 0.5 * kDuration);
  EXPECT_EQ(metric(m, "first_contact_s"), kOnset);
  EXPECT_EQ(metric(m, "num_impacts"), 1.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 8.0);
  EXPECT_EQ(linksHitString(run), "4");
  EXPECT_EQ(metric(m, "impact_speed_normal_m_per_s"), kSpeed);
  EXPECT_TRUE(std::isnan(metric(m, "impact_speed_m_per_s")));  // no row in contact to read it from
  EXPECT_EQ(metric(m, "contact_impulse_Ns"), kImpulse);
  EXPECT_EQ(metric(m, "total_contact_impulse_Ns"), kImpulse);
}

// The same events as an older file stores them (values 0, no contact_peak):
// the contact is still there, its force and impulse are not known.
TEST(ContactEvents, WithoutValuesASubTickContactCountsButHasNoForce) {
  const RunResult run = subTickRun(false);
  EXPECT_FALSE(contactEventsCarryValues(run));
  EXPECT_TRUE(contactEventsCarryValues(subTickRun(true)));
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "first_contact_s"), kOnset);
  EXPECT_EQ(metric(m, "num_impacts"), 1.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 8.0);
  EXPECT_EQ(metric(m, "peak_contact_force_N"), 0.0);
  EXPECT_TRUE(std::isnan(metric(m, "peak_contact_link")));
  EXPECT_TRUE(std::isnan(metric(m, "impact_speed_normal_m_per_s")));
  EXPECT_TRUE(std::isnan(metric(m, "contact_impulse_Ns")));
}

// Link 4 from 100.5 ms to 105.5 ms; rows 101..105 inside it.
RunResult rowsAndEventsRun(double event_peak) {
  RunResult run = quietRun(300);
  const double f[] = {10.0, 40.0, 60.0, 30.0, 5.0};
  for (std::size_t i = 0; i < 5; ++i) touch(run, 101 + i, 4, f[i]);
  run.penetration_rate[101][3] = 0.9;  // the row's δ̇, not the onset's
  event(run, 0.1005, "contact_onset", 4, 0.4);
  event(run, 0.1025, "contact_peak", 4, event_peak);
  event(run, 0.1055, "contact_loss", 4, 0.15);
  return run;
}

TEST(ContactEvents, PeakIsTheLargerOfThePeakEventsAndTheRowsInside) {
  std::vector<ContactEpisode> e = contactEpisodes(rowsAndEventsRun(62.0), 0.005);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].peak_force_N, 62.0);  // the localised maximum between rows 102 and 103
  EXPECT_EQ(e[0].peak_time_s, 0.1025);
  EXPECT_EQ(e[0].onset_normal_speed_m_per_s, 0.4);  // the onset event's, not row 101's 0.9
  EXPECT_EQ(e[0].peak_link_first_tick, 101u);
  const RunResult smaller = rowsAndEventsRun(55.0);  // an earlier, smaller local maximum
  e = contactEpisodes(smaller, 0.005);
  EXPECT_NEAR(e[0].peak_force_N, 60.0, 1e-12);  // row 103 bounds the peak from below
  EXPECT_EQ(e[0].peak_time_s, smaller.t[103]);
}

TEST(ContactEvents, WithoutValuesTheOnsetSpeedComesFromTheFirstRowInContact) {
  RunResult run = rowsAndEventsRun(0.0);
  run.events.erase(run.events.begin() + 1);  // no contact_peak
  for (RunEvent& ev : run.events) ev.value = 0.0;
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.005);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].peak_force_N, 60.0, 1e-12);
  EXPECT_EQ(e[0].onset_normal_speed_m_per_s, 0.9);
  EXPECT_TRUE(std::isnan(e[0].impulse_Ns));
  EXPECT_EQ(e[0].onset_s, 0.1005);  // the localised onset all the same
}

// Link 4: [100, 110.9] ms, then [115.8, 120] ms (a 4.9 ms gap: the ticks
// would see 110 -> 116, 5 ms apart); link 5: [140, 150] ms, 20 ms later.
RunResult threeContactsRun() {
  RunResult run = quietRun(300);
  event(run, 0.1000, "contact_onset", 4, 0.6);
  event(run, 0.1040, "contact_peak", 4, 30.0);
  event(run, 0.1109, "contact_loss", 4, 0.5);
  event(run, 0.1158, "contact_onset", 4, 0.2);
  event(run, 0.1170, "contact_peak", 4, 12.0);
  event(run, 0.1200, "contact_loss", 4, 0.2);
  event(run, 0.1400, "contact_onset", 5, 0.1);
  event(run, 0.1450, "contact_peak", 5, 8.0);
  event(run, 0.1500, "contact_loss", 5, 0.1);
  return run;
}

TEST(ContactEvents, ContactsCloserThanTheMergeGapAreOneImpactOnEventTimes) {
  const RunResult run = threeContactsRun();
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.005);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].onset_s, 0.1000);
  EXPECT_EQ(e[0].loss_s, 0.1200);
  EXPECT_EQ(e[0].contacts.size(), 2u);
  EXPECT_NEAR(e[0].impulse_Ns, 0.7, 1e-15);
  EXPECT_EQ(e[0].peak_force_N, 30.0);
  EXPECT_EQ(e[1].onset_s, 0.1400);
  EXPECT_EQ(e[1].links_mask, 1u << 4);
  EXPECT_EQ(contactEpisodes(run, 0.004).size(), 3u);  // a gap of 4.9 ms is not < 4 ms

  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "num_impacts"), 2.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 24.0);
  EXPECT_NEAR(metric(m, "contact_impulse_Ns"), 0.7, 1e-15);  // the impact holding the 30 N peak
  EXPECT_NEAR(metric(m, "total_contact_impulse_Ns"), 0.8, 1e-15);
  EXPECT_EQ(metric(m, "impact_speed_normal_m_per_s"), 0.6);
}

TEST(ContactEvents, EventsOutOfOrderArePairedInTimeOrder) {
  RunResult run = threeContactsRun();
  std::reverse(run.events.begin(), run.events.end());
  EXPECT_EQ(contactEpisodes(run, 0.005).size(), 2u);
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "peak_contact_force_N"), 30.0);
}

// Link 4 touches [200, 230] ms with a 40 N peak; link 5 [210, 220] ms with 55 N.
TEST(ContactEvents, TwoLinksInOneImpactTakeThePeakLinksOnsetSpeed) {
  RunResult run = quietRun(300);
  event(run, 0.2000, "contact_onset", 4, 0.6);
  event(run, 0.2100, "contact_onset", 5, 0.3);
  event(run, 0.2120, "contact_peak", 4, 40.0);
  event(run, 0.2150, "contact_peak", 5, 55.0);
  event(run, 0.2200, "contact_loss", 5, 0.25);
  event(run, 0.2300, "contact_loss", 4, 0.5);
  const std::vector<ContactEpisode> e = contactEpisodes(run, 0.005);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].links_mask, (1u << 3) | (1u << 4));
  EXPECT_EQ(e[0].peak_link, 5);
  EXPECT_EQ(e[0].onset_normal_speed_m_per_s, 0.3);
  EXPECT_EQ(e[0].loss_s, 0.2300);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "peak_contact_force_N"), 55.0);
  EXPECT_EQ(metric(m, "peak_contact_link"), 5.0);
  EXPECT_EQ(metric(m, "first_contact_s"), 0.2000);
  EXPECT_EQ(metric(m, "contact_impulse_Ns"), 0.75);
  EXPECT_EQ(linksHitString(run), "4,5");
}

TEST(ContactEvents, ARunEndingInContact) {
  RunResult run = quietRun(300);  // last tick 0.299
  event(run, 0.2955, "contact_onset", 7, 0.2);
  event(run, run.t.back(), "contact_open_at_end", 7, 0.01);
  for (std::size_t k = 296; k <= 299; ++k) touch(run, k, 7, static_cast<double>(k - 290));
  const std::vector<LinkContactSpan> c = linkContacts(run);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].open_at_end);
  EXPECT_EQ(c[0].loss_s, run.t.back());
  EXPECT_NEAR(c[0].peak_force_N, 9.0, 1e-12);  // the last row (299) is inside
  EXPECT_EQ(c[0].impulse_Ns, 0.01);

  run.events.pop_back();  // an onset never closed (written before contact_open_at_end)
  const std::vector<LinkContactSpan> open = linkContacts(run);
  ASSERT_EQ(open.size(), 1u);
  EXPECT_TRUE(open[0].open_at_end);
  EXPECT_EQ(open[0].loss_s, run.t.back());
  EXPECT_NEAR(open[0].peak_force_N, 9.0, 1e-12);
  EXPECT_TRUE(std::isnan(open[0].impulse_Ns));  // no value closes it
}

TEST(ContactEvents, ALossWithoutOnsetStartsAtTheRunsStart) {
  RunResult run = quietRun(100);
  for (std::size_t k = 0; k <= 20; ++k) touch(run, k, 3, 5.0);
  event(run, 0.0205, "contact_loss", 3, 0.0);
  const std::vector<LinkContactSpan> c = linkContacts(run);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].onset_s, 0.0);
  EXPECT_EQ(c[0].loss_s, 0.0205);
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "first_contact_s"), 0.0);
}

TEST(ContactEvents, DetectionDelayIsMeasuredFromTheLocalisedOnset) {
  RunResult run = quietRun(300);
  event(run, 0.2004, "contact_onset", 4, 0.5);
  event(run, 0.2080, "contact_loss", 4, 0.1);
  run.r[203][2] = 0.9;   // r_low,3 = 1 N·m: below
  run.r[205][2] = -1.5;  // above
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "detection_time_s"), run.t[205]);
  EXPECT_DOUBLE_EQ(metric(m, "detection_delay_s"), run.t[205] - 0.2004);
  EXPECT_DOUBLE_EQ(metric(m, "contact_detection_delay_s"), run.t[205] - 0.2004);
}

// Where two adjacent capsules overlap the sphere only the deeper acts: link 5's
// events say it touched, its rows and values say it carried nothing.
TEST(ContactEvents, ALinkThatTouchedWithoutLoadIsNotHit) {
  RunResult run = quietRun(300);
  for (std::size_t k = 101; k <= 119; ++k) touch(run, k, 4, 20.0);
  event(run, 0.1005, "contact_onset", 4, 0.0);
  event(run, 0.1050, "contact_onset", 5, 0.0);
  event(run, 0.1100, "contact_loss", 5, 0.0);
  event(run, 0.1195, "contact_loss", 4, 0.0);
  EXPECT_EQ(linksHitString(run), "4");  // rows inside link 5's contact: no force, no penetration

  for (RunEvent& e : run.events)
    if (e.index == 4) e.value = e.kind == "contact_onset" ? 0.5 : 0.38;
  event(run, 0.2003, "contact_onset", 6, 0.1);  // a 0.2 ms touch between ticks, with values
  event(run, 0.2005, "contact_loss", 6, 0.0);  // and no load: not hit either
  EXPECT_EQ(linksHitString(run), "4");
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "num_impacts"), 1.0);
  run.events.back().value = 1e-4;  // the same touch with an impulse: hit
  EXPECT_EQ(linksHitString(run), "4,6");
}

// A contact between ticks still makes the ticks after it "not free motion".
TEST(ContactEvents, TheFreeMotionWindowFollowsTheEvents) {
  RunResult run = subTickRun(true);
  run.r[300][0] = 3.0;  // r_low,1 = 2: a detection 26 ms after the impact
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "false_alarm_count"), 0.0);
  run.events.clear();
  EXPECT_EQ(metric(computeMetrics(run, testContext()), "false_alarm_count"), 1.0);
}

TEST(ContactEvents, NoContactRules) {
  RunResult run = quietRun(100);
  event(run, 0.05, "mode_reacting", 2, 3.5);
  const MetricList m = computeMetrics(run, testContext());
  EXPECT_EQ(metric(m, "peak_contact_force_N"), 0.0);
  EXPECT_EQ(metric(m, "contact_impulse_Ns"), 0.0);
  EXPECT_EQ(metric(m, "total_contact_impulse_Ns"), 0.0);
  EXPECT_EQ(metric(m, "num_impacts"), 0.0);
  EXPECT_EQ(metric(m, "links_hit_mask"), 0.0);
  for (const char* name : {"first_contact_s", "detection_delay_s", "impact_speed_normal_m_per_s",
                           "impact_speed_m_per_s", "peak_contact_link", "peak_contact_time_s"})
    EXPECT_TRUE(std::isnan(metric(m, name))) << name;
  run.penetration.clear();  // neither contact events nor rows to judge from
  const MetricList unknown = computeMetrics(run, testContext());
  for (const char* name : {"peak_contact_force_N", "num_impacts", "links_hit_mask", "contact_impulse_Ns"})
    EXPECT_TRUE(std::isnan(metric(unknown, name))) << name;
}

}  // namespace
}  // namespace lwr
