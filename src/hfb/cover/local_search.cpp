#include "hfb/cover/local_search.hpp"

#include <algorithm>
#include <cassert>
#include <random>
#include <tuple>

namespace hfb {
namespace {

/// The search's state: the chosen columns, how often each row is covered, the row weights and
/// each column's score. A chosen column's score is minus the weight of the rows only it covers
/// (what dropping it uncovers); another column's is the weight of the uncovered rows it covers
/// (what adding it covers).
class RowWeightedSearch {
 public:
  RowWeightedSearch(const std::vector<std::vector<int>>& column_rows,
                    const std::vector<std::vector<int>>& row_columns)
      : column_rows_(column_rows),
        row_columns_(row_columns),
        chosen_(column_rows.size(), 0),
        position_(column_rows.size(), -1),
        score_(column_rows.size(), 0),
        changed_(column_rows.size(), 0),
        cover_count_(row_columns.size(), 0),
        weight_(row_columns.size(), 1),
        uncovered_position_(row_columns.size(), -1) {
    // Nothing chosen yet: every row is uncovered, of weight 1.
    for (int r = 0; r < static_cast<int>(row_columns.size()); ++r) uncover(r);
    for (std::size_t c = 0; c < column_rows.size(); ++c) {
      score_[c] = static_cast<std::int64_t>(column_rows[c].size());
    }
  }

  std::vector<int> run(const std::vector<int>& start, const LocalSearchOptions& options) {
    for (int c : start) add(c);
    assert(uncovered_.empty());
    std::vector<int> best = start;
    std::mt19937 random(options.random_seed);
    int last_added = -1;
    while (work_ < options.work) {
      ++step_;
      if (uncovered_.empty()) {
        best = members_;
        if (static_cast<int>(best.size()) <= options.lower_bound || members_.size() == 1) break;
        remove(column_to_drop(-1));
        continue;
      }
      const int dropped = column_to_drop(last_added);
      remove(dropped);
      const int row = uncovered_[random() % uncovered_.size()];
      last_added = column_to_add(row, dropped);
      add(last_added);
      weigh_uncovered();
    }
    std::sort(best.begin(), best.end());
    return best;
  }

 private:
  void uncover(int r) {
    uncovered_position_[r] = static_cast<int>(uncovered_.size());
    uncovered_.push_back(r);
  }

  void cover(int r) {
    const int at = uncovered_position_[r];
    uncovered_[at] = uncovered_.back();
    uncovered_position_[uncovered_[at]] = at;
    uncovered_.pop_back();
    uncovered_position_[r] = -1;
  }

  // The chosen column other than `c` that covers row r (there is exactly one).
  [[nodiscard]] int other_chosen(int r, int c) {
    for (int other : row_columns_[r]) {
      ++work_;
      if (other != c && chosen_[other]) return other;
    }
    assert(false);
    return -1;
  }

  void add(int c) {
    chosen_[c] = 1;
    position_[c] = static_cast<int>(members_.size());
    members_.push_back(c);
    changed_[c] = step_;
    score_[c] = -score_[c];  // the rows it newly covers are those only it covers now
    for (int r : column_rows_[c]) {
      ++work_;
      if (++cover_count_[r] == 1) {
        cover(r);
        for (int other : row_columns_[r]) {
          ++work_;
          if (other != c) score_[other] -= weight_[r];
        }
      } else if (cover_count_[r] == 2) {
        score_[other_chosen(r, c)] += weight_[r];
      }
    }
  }

  void remove(int c) {
    chosen_[c] = 0;
    const int at = position_[c];
    members_[at] = members_.back();
    position_[members_[at]] = at;
    members_.pop_back();
    position_[c] = -1;
    changed_[c] = step_;
    score_[c] = -score_[c];  // the rows only it covered are the ones it uncovers
    for (int r : column_rows_[c]) {
      ++work_;
      if (--cover_count_[r] == 0) {
        uncover(r);
        for (int other : row_columns_[r]) {
          ++work_;
          if (other != c) score_[other] += weight_[r];
        }
      } else if (cover_count_[r] == 1) {
        score_[other_chosen(r, c)] -= weight_[r];
      }
    }
  }

  // Highest score first, then the column unchanged the longest, then the lower index.
  [[nodiscard]] bool better(int a, int b) const {
    return std::make_tuple(score_[a], -changed_[a], -a) >
           std::make_tuple(score_[b], -changed_[b], -b);
  }

  // The chosen column whose removal uncovers the least weight, `tabu` (just added) only when it
  // is the only one.
  [[nodiscard]] int column_to_drop(int tabu) {
    int best = -1;
    for (int c : members_) {
      ++work_;
      if (c != tabu && (best < 0 || better(c, best))) best = c;
    }
    return best >= 0 ? best : tabu;
  }

  // The column covering row r with the most uncovered weight, `tabu` (just dropped) only when
  // it is the only one.
  [[nodiscard]] int column_to_add(int r, int tabu) {
    int best = -1;
    for (int c : row_columns_[r]) {
      ++work_;
      if (c != tabu && (best < 0 || better(c, best))) best = c;
    }
    return best >= 0 ? best : tabu;
  }

  // Rows left uncovered weigh more: every column covering one gains.
  void weigh_uncovered() {
    for (int r : uncovered_) {
      ++weight_[r];
      for (int c : row_columns_[r]) {
        ++work_;
        ++score_[c];
      }
    }
  }

  const std::vector<std::vector<int>>& column_rows_;
  const std::vector<std::vector<int>>& row_columns_;
  std::vector<char> chosen_;
  std::vector<int> members_;   // the chosen columns, in no order
  std::vector<int> position_;  // of each chosen column in members_, else -1
  std::vector<std::int64_t> score_;
  std::vector<std::int64_t> changed_;  // the step a column was last added or dropped
  std::vector<int> cover_count_;
  std::vector<std::int64_t> weight_;
  std::vector<int> uncovered_;
  std::vector<int> uncovered_position_;
  std::int64_t step_ = 0;
  std::int64_t work_ = 0;
};

}  // namespace

std::vector<int> shrink_cover(const std::vector<int>& start,
                              const std::vector<std::vector<int>>& column_rows,
                              const std::vector<std::vector<int>>& row_columns,
                              const LocalSearchOptions& options) {
  if (start.empty()) return start;
  return RowWeightedSearch(column_rows, row_columns).run(start, options);
}

}  // namespace hfb
