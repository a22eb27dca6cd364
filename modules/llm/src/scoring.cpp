#include "coco/llm/scoring.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace coco::llm {
namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

std::string Trim(const std::string& s, const char* chars) {
  const size_t b = s.find_first_not_of(chars);
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(chars);
  return s.substr(b, e - b + 1);
}

// SentencePiece marks a leading space with U+2581 ("▁"); some servers return it raw.
std::string NormaliseSpace(std::string t) {
  const std::string sp = "\xE2\x96\x81";
  for (size_t p = t.find(sp); p != std::string::npos; p = t.find(sp, p + 1)) t.replace(p, 3, " ");
  // GPT-2 style byte-level BPE marks a space with U+0120 ("Ġ").
  const std::string g = "\xC4\xA0";
  for (size_t p = t.find(g); p != std::string::npos; p = t.find(g, p + 1)) t.replace(p, 2, " ");
  return t;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::vector<size_t> CyclicOrder(size_t n, int k, int orders) {
  std::vector<size_t> order(n);
  if (n == 0) return order;
  if (orders < 1) orders = 1;
  const size_t shift = (static_cast<size_t>(k) * n / static_cast<size_t>(orders)) % n;
  for (size_t j = 0; j < n; ++j) order[j] = (j + shift) % n;
  return order;
}

std::vector<double> FloorNormalise(std::vector<double> p, double floor) {
  double sum = 0;
  for (double& v : p) {
    if (!(v >= floor)) v = floor;  // also replaces NaN
    sum += v;
  }
  if (sum > 0)
    for (double& v : p) v /= sum;
  return p;
}

double LogSumExp(const std::vector<double>& v) {
  double m = kNegInf;
  for (double x : v) m = std::max(m, x);
  if (m == kNegInf) return kNegInf;
  double s = 0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

std::vector<double> Softmax(const std::vector<double>& logits) {
  std::vector<double> p(logits.size(), 0.0);
  const double lse = LogSumExp(logits);
  if (lse == kNegInf) return p;
  for (size_t i = 0; i < logits.size(); ++i)
    p[i] = logits[i] == kNegInf ? 0.0 : std::exp(logits[i] - lse);
  return p;
}

std::vector<double> LetterLogprobs(const TopLogprobs& top, size_t n_options) {
  std::vector<std::vector<double>> variants(n_options);
  for (const TokenLogprob& t : top) {
    const std::string s = Trim(NormaliseSpace(t.token), " \t\n()[].:*");
    if (s.size() != 1) continue;
    const int idx = s[0] - 'A';
    if (idx >= 0 && static_cast<size_t>(idx) < n_options) variants[idx].push_back(t.logprob);
  }
  std::vector<double> out(n_options, kNegInf);
  for (size_t i = 0; i < n_options; ++i) out[i] = LogSumExp(variants[i]);
  return out;
}

double FirstTokenLogprob(const TopLogprobs& top, const std::string& continuation,
                         std::string* matched) {
  matched->clear();
  double best = kNegInf, lowest = 0;
  size_t best_len = 0;
  const std::string cont = Lower(continuation);
  for (const TokenLogprob& t : top) {
    lowest = std::min(lowest, t.logprob);
    const std::string tok = Lower(NormaliseSpace(t.token));
    if (tok.empty() || Trim(tok, " ").empty()) continue;
    if (cont.compare(0, tok.size(), tok) != 0) continue;
    // Longest match wins (" living" over " l"); among equal lengths the more likely token.
    if (tok.size() > best_len || (tok.size() == best_len && t.logprob > best)) {
      best_len = tok.size();
      best = t.logprob;
      *matched = tok;
    }
  }
  return matched->empty() ? lowest : best;
}

std::vector<double> ClozeDistribution(const std::vector<double>& lp_object,
                                      const std::vector<double>& lp_null, double temperature) {
  std::vector<double> s(lp_object.size());
  for (size_t i = 0; i < s.size(); ++i) s[i] = (lp_object[i] - lp_null[i]) / temperature;
  return Softmax(s);
}

double TrueProbability(const TopLogprobs& top) {
  std::vector<double> yes, no;
  for (const TokenLogprob& t : top) {
    const std::string s = Lower(Trim(NormaliseSpace(t.token), " \t\n.\"'*:"));
    if (s == "true" || s == "yes") yes.push_back(t.logprob);
    if (s == "false" || s == "no") no.push_back(t.logprob);
  }
  if (yes.empty() && no.empty()) return -1;
  const double ly = LogSumExp(yes), ln = LogSumExp(no);
  return Softmax({ly, ln})[0];
}

}  // namespace coco::llm
