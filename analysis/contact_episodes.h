#pragma once
// Contact episodes of a run, from the integrator's localised contact events
// (run.events: contact_onset, contact_peak, contact_loss, contact_open_at_end;
// docs/schema.md "Contact metrics" says what the metrics read), with the rows
// as lower bounds of the force. A contact stiff enough to begin and end
// between two controller ticks has no row in contact: only the events see it.
//
// Rules (docs/schema.md, "Contact metrics"):
//  - Link contacts: per link, each contact_onset pairs with the next
//    contact_loss or contact_open_at_end of that link (events taken in time
//    order). An onset left open ends at the end of the run (open_at_end); a
//    loss with no onset before it starts at the run's start (a run that
//    started in contact, written before onsets at t = 0 existed).
//  - Values: the run's events "carry values" when it has a contact_peak event
//    or a contact event with a non-zero value (every contact that carried load
//    has an impulse > 0). Files written before the simulator stored them, and
//    runs built by hand, carry value 0: then impulses are NaN and the onset
//    speed comes from the rows.
//  - Load: the contact events follow each capsule's own gap, but where two
//    adjacent capsules both overlap the sphere only the deeper one acts
//    (contact/obstacle_contact.h). A link contact counts only when that link
//    carried load in it: a contact_peak value, an impulse, a row force or a
//    row penetration > 0; or, when the events carry no values, when no row
//    lies inside it (nothing can tell, so the contact is kept).
//  - Rows inside a link contact: onset <= t_k < loss (t_k <= loss when open
//    at the end). They are exact samples of accepted states, so their forces
//    are lower bounds of the peak; the force at onset and loss is 0 (δ = 0,
//    contact/sphere_capsule.h).
//  - Fallback: a run without any contact event (runs built by hand, readers
//    of summaries) takes its link contacts from the rows: each maximal run of
//    ticks with penetration > 0 on a link, from its first tick to the first
//    tick without (as the metrics did before the events existed).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "analysis/run_result.h"

namespace lwr {

// One link's contact, onset to loss.
struct LinkContactSpan {
  static constexpr std::size_t kNoTick = std::numeric_limits<std::size_t>::max();
  int link = 0;                 // 1..7
  double onset_s = 0.0;         // localised onset (or the tick, in the row fallback)
  double loss_s = 0.0;          // localised loss; the end of the run if open_at_end
  bool open_at_end = false;     // still touching when the run ended
  double peak_force_N = 0.0;    // max of the contact_peak values and the row forces inside; NaN if a row is NaN
  double peak_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN when peak_force_N is 0
  double impulse_Ns = std::numeric_limits<double>::quiet_NaN();   // ∫F_n dt (loss value); NaN without values
  // Normal approach speed δ̇ at onset (m/s, > 0 approaching): the onset
  // event's value, or without values the row penetration_rate at first_tick.
  double onset_normal_speed_m_per_s = std::numeric_limits<double>::quiet_NaN();
  std::size_t first_tick = kNoTick;  // first row inside with penetration > 0 on this link
};

// One impact: the link contacts of all links whose union has no gap of
// merge_gap_s or more (the num_impacts notion).
struct ContactEpisode {
  double onset_s = 0.0;      // earliest onset of its link contacts
  double loss_s = 0.0;       // latest loss
  bool open_at_end = false;  // some link still touching at the end
  unsigned links_mask = 0;   // bit j-1 for link j
  double peak_force_N = 0.0;           // max over its link contacts (NaN if one is NaN)
  double peak_time_s = std::numeric_limits<double>::quiet_NaN();
  int peak_link = 0;                   // 1..7 of the largest peak (ties: the earliest onset); 0 if none
  double impulse_Ns = std::numeric_limits<double>::quiet_NaN();  // sum over its link contacts
  double onset_normal_speed_m_per_s = std::numeric_limits<double>::quiet_NaN();  // of the peak link's contact
  std::size_t peak_link_first_tick = LinkContactSpan::kNoTick;      // that contact's first_tick
  std::vector<LinkContactSpan> contacts;   // in onset order
};

// Whether the run's contact events carry values (rules above).
bool contactEventsCarryValues(const RunResult& run);

// The counted link contacts of the run, in onset order (ties: link order).
// Empty when the run has neither contact events nor N rows of penetration.
std::vector<LinkContactSpan> linkContacts(const RunResult& run);

// The impacts in time order: link contacts merged while the next onset comes
// less than merge_gap_s after the latest loss so far.
std::vector<ContactEpisode> contactEpisodes(const std::vector<LinkContactSpan>& contacts, double merge_gap_s);
std::vector<ContactEpisode> contactEpisodes(const RunResult& run, double merge_gap_s);

// Whether the run's contact can be judged: it has contact events, or N rows
// of penetration for the row fallback.
bool contactKnown(const RunResult& run);

// Bit j-1 set for every link j with a counted contact.
unsigned linksHitMask(const RunResult& run);
// The links of linksHitMask, ascending, comma-separated ("4,5"); "" if none.
std::string linksHitString(const RunResult& run);

}  // namespace lwr
