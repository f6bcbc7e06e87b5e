#include "engine/models/model_expression.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/numerics/balancing.hpp"

namespace ctrlsweep {
namespace {

using Complex = std::complex<double>;

// Texts longer than kQuotedLength are quoted in messages by their first kQuotedStart
// characters and their length (a message that repeats a 4,000-character text helps nobody).
constexpr std::size_t kQuotedLength = 256;
constexpr std::size_t kQuotedStart = 100;
constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

// ---------------------------------------------------------------------------------------
// Tokens

enum class TokenKind : unsigned char {
  kNumber, kImaginary, kName, kPlus, kMinus, kStar, kSlash, kCaret,
  kLeftParen, kRightParen, kLeftBracket, kRightBracket, kComma, kSemicolon, kEnd
};

struct Token {
  TokenKind kind = TokenKind::kEnd;
  int position = 0;       // 1-based
  std::string_view text;  // a view into the expression's text
  double value = 0.0;     // kNumber: the value; kImaginary: the imaginary part
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }

bool starts_operand(TokenKind kind) {
  return kind == TokenKind::kNumber || kind == TokenKind::kImaginary || kind == TokenKind::kName ||
         kind == TokenKind::kLeftParen;
}

std::string describe(const Token& token) {
  return token.kind == TokenKind::kEnd ? std::string("the end of the text") : fmt::format("'{}'", token.text);
}

// A character the lexer does not know: printable ASCII as itself, a UTF-8 sequence whole
// (the first non-ASCII byte ends lexing, so its byte offset is its character position).
std::string describe_character(std::string_view text, std::size_t at) {
  const auto byte = static_cast<unsigned char>(text[at]);
  if (byte >= 0x20 && byte < 0x7f) return fmt::format("'{}'", text[at]);
  if (byte >= 0xc0 && byte < 0xf8) {
    const std::size_t length = byte < 0xe0 ? 2 : byte < 0xf0 ? 3 : 4;
    return fmt::format("'{}' (only ASCII characters are allowed)", text.substr(at, length));
  }
  if (byte < 0x80) return fmt::format("U+{:04X}", static_cast<unsigned>(byte));
  return fmt::format("byte 0x{:02X}", static_cast<unsigned>(byte));
}

std::string format_complex(Complex z) { return fmt::format("{}{:+}j", z.real(), z.imag()); }

// ---------------------------------------------------------------------------------------
// Characteristic polynomials for the ss form
//
// det(sI - M) by La Budde's method: an orthogonal reduction to upper Hessenberg form H,
// then the characteristic polynomials p_k of the leading k x k blocks of H by the
// recursion p_{k+1} = (s - h_kk) p_k - sum_{i<k} h_ik (h_{i+1,i} ... h_{k,k-1}) p_i.
// Why not MATLAB's poly (the eigenvalues, then prod (s - lambda)): the eigenvalues need an
// iteration that can fail, complex arithmetic, and turn the integer coefficients of an
// exact companion, triangular or 2 x 2 matrix into values a few ulps off; La Budde's
// recursion is direct, real, O(n^3), exact on such matrices (they are Hessenberg already,
// or their transpose is, so no reduction is done), and not affected by ill-conditioned
// eigenvalues (Rehman & Ipsen, "La Budde's method for computing characteristic
// polynomials", arXiv:1104.3769, 2011, who also find it more accurate than poly for
// nonsymmetric matrices).

bool is_upper_hessenberg(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = j + 2; i < m.rows(); ++i) {
      if (m(i, j) != 0.0) return false;
    }
  }
  return true;
}

// det(sI - h), lowest power first, for upper Hessenberg h. With `absolute`, the same
// recursion on |h| with every sign made +: the sum of the absolute values of the terms of
// each coefficient's expansion (each term a product of entries of h), for error bounds.
std::vector<double> la_budde(const Eigen::MatrixXd& h, bool absolute) {
  const int n = static_cast<int>(h.rows());
  const auto entry = [&](int i, int j) { return absolute ? std::abs(h(i, j)) : h(i, j); };
  std::vector<std::vector<double>> p(static_cast<std::size_t>(n) + 1);
  p[0] = {1.0};
  for (int k = 0; k < n; ++k) {
    std::vector<double> next(static_cast<std::size_t>(k) + 2, 0.0);
    const double diagonal = absolute ? -entry(k, k) : entry(k, k);
    for (int j = 0; j <= k; ++j) {
      next[j + 1] += p[k][j];
      next[j] -= diagonal * p[k][j];
    }
    double chain = 1.0;  // h_{i+1,i} ... h_{k,k-1}
    for (int i = k - 1; i >= 0; --i) {
      chain *= entry(i + 1, i);
      if (chain == 0.0) break;  // a zero subdiagonal entry: every further term is zero
      const double factor = absolute ? -entry(i, k) * chain : entry(i, k) * chain;
      for (int j = 0; j <= i; ++j) next[j] -= factor * p[i][j];
    }
    p[k + 1] = std::move(next);
  }
  return p[n];
}

// C(n, m) ((r + delta)^m - r^m): how far a perturbation of 2-norm at most delta can move
// the coefficient of s^(n-m) of det(sI - M) for ||M||_2 <= r (that coefficient is a sum of
// C(n, m) principal minors of order m, and |det(X + E) - det X| <= (|X| + |E|)^m - |X|^m;
// Ipsen & Rehman, "Perturbation bounds for determinants and characteristic polynomials",
// SIAM J. Matrix Anal. Appl. 30, 2008). In logarithms, against overflow of the binomial and the power; infinity where the
// bound itself overflows.
double normwise_change(int n, int m, double r, double delta) {
  if (delta == 0.0 || m == 0) return 0.0;
  double log_binomial = 0.0;
  for (int i = 1; i <= m; ++i) log_binomial += std::log(static_cast<double>(n - m + i) / i);
  const double log_power_change = r == 0.0 ? m * std::log(delta)
                                           : m * std::log(r) + std::log(std::expm1(m * std::log1p(delta / r)));
  return std::exp(log_binomial + log_power_change);
}

struct Characteristic {
  std::vector<double> coefficients;  // det(sI - m), lowest power first, monic
  std::vector<double> bound;         // a first-order bound on each coefficient's error
};

// det(sI - m_exact) for m = m_exact + E, |E| <= relative * y entrywise (y >= |m|; relative 0
// when m is exact), with a bound on the error of each computed coefficient against the
// exact one, from three sources:
//  - the recursion: each of its terms passes through at most n(n + 5)/2 roundings (a
//    product of up to n entries, and at each of the n steps a sum of up to n + 1 terms), so
//    its error is at most n(n + 5)/2 u times the sum of the terms' magnitudes;
//  - E: where m and y are both Hessenberg in the same orientation, E changes each term by at
//    most n * relative times its value on y (the terms are products of at most n entries);
//    otherwise normwise, with ||E||_F <= relative ||y||_F after the balancing;
//  - the reduction to Hessenberg form, when one is needed: Householder's reduction is the
//    exact similarity of a matrix within c n^2 u ||M||_F of M (Golub & Van Loan), c = 2 here.
// m is balanced first (exact, powers of two), so ||M||_F is that of the balanced matrix:
// a graded matrix would otherwise have a bound dominated by its largest entries.
Characteristic characteristic(const Eigen::MatrixXd& m, const Eigen::MatrixXd& y, double relative) {
  const int n = static_cast<int>(m.rows());
  const double recursion = 0.5 * n * (n + 5) * kUnitRoundoff;
  Characteristic result;
  const bool upper = is_upper_hessenberg(m);
  if (upper || is_upper_hessenberg(m.transpose())) {
    // det(sI - M) = det(sI - M^T): a lower Hessenberg matrix (the controllable canonical
    // form, say) is the transpose of an upper one, and goes without a reduction too.
    const Eigen::MatrixXd h = upper ? m : m.transpose();
    result.coefficients = la_budde(h, false);
    const std::vector<double> magnitude = la_budde(h, true);
    result.bound.resize(magnitude.size());
    const Eigen::MatrixXd yh = upper ? y : y.transpose();
    const bool structured = relative == 0.0 || is_upper_hessenberg(yh);
    const std::vector<double> on_y = relative != 0.0 && structured ? la_budde(yh, true) : std::vector<double>();
    double balanced_norm = 0.0, perturbation = 0.0;
    if (!structured) {
      Eigen::MatrixXd balanced = m;
      Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
      balance_by_powers_of_two(balanced, &scale);
      balanced_norm = balanced.norm();
      Eigen::MatrixXd y_balanced = scale.cwiseInverse().asDiagonal() * y * scale.asDiagonal();
      perturbation = relative * y_balanced.norm();
    }
    for (std::size_t k = 0; k < magnitude.size(); ++k) {
      result.bound[k] = recursion * magnitude[k];
      if (!on_y.empty()) result.bound[k] += n * relative * on_y[k];
      if (!structured) result.bound[k] += normwise_change(n, n - static_cast<int>(k), balanced_norm, perturbation);
    }
    return result;
  }
  Eigen::MatrixXd balanced = m;
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  balance_by_powers_of_two(balanced, &scale);
  const double norm = balanced.norm();
  const Eigen::MatrixXd y_balanced = scale.cwiseInverse().asDiagonal() * y * scale.asDiagonal();
  const double perturbation = 2.0 * n * n * kUnitRoundoff * norm + relative * y_balanced.norm();
  const Eigen::MatrixXd h = Eigen::HessenbergDecomposition<Eigen::MatrixXd>(balanced).matrixH();
  result.coefficients = la_budde(h, false);
  const std::vector<double> magnitude = la_budde(h, true);
  result.bound.resize(magnitude.size());
  for (std::size_t k = 0; k < magnitude.size(); ++k) {
    result.bound[k] = recursion * magnitude[k] + normwise_change(n, n - static_cast<int>(k), norm, perturbation);
  }
  return result;
}

// Numerator and denominator of C (sI - A)^{-1} B + D, lowest power first:
// den = det(sI - A), num = det(sI - A + BC) - det(sI - A) + D det(sI - A), the difference
// being C adj(sI - A) B (the matrix determinant lemma).
//  - B and C are first scaled by powers of two (exact, undone exactly after) so that
//    ||B|| ||C|| ~ ||A||: the difference is linear in BC, and with BC far smaller than A it
//    would vanish in the rounding of A - BC (B C = 1e-20 against A of order one would give
//    a zero numerator), with BC far larger it would swamp A.
//  - The difference cancels by construction (exactly in its s^n term: both are monic), and
//    the rounding leaves noise of order u in coefficients that are exactly zero (a relative
//    degree above one): 1e-17 s^2 in place of 0 adds a zero of order 1e17 and makes the
//    numerator look one degree higher. A coefficient of the difference no larger than the
//    bound on its rounding error (characteristic() above; the sum of the two bounds) has
//    no correct digit, and zero is within its error: it is set to zero. The denominator,
//    monic, keeps its degree whatever its rounding, and is left as computed.
struct Polynomials {
  std::vector<double> numerator, denominator;
};

Polynomials ss_polynomials(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c, double d) {
  const int n = static_cast<int>(a.rows());
  const Characteristic den = characteristic(a, a.cwiseAbs(), 0.0);
  Polynomials result{std::vector<double>(static_cast<std::size_t>(n) + 1, 0.0), den.coefficients};
  const double norm_a = a.norm(), norm_b = b.norm(), norm_c = c.norm();
  if (norm_b != 0.0 && norm_c != 0.0) {
    const double half_target = norm_a != 0.0 ? 0.5 * std::log2(norm_a) : 0.0;
    // Clamped where 2^exponent would overflow (B or C near the underflow threshold).
    const auto scale_exponent = [&](double norm) {
      return static_cast<int>(std::clamp(std::lround(half_target - std::log2(norm)), -1000L, 1000L));
    };
    const int exponent_b = scale_exponent(norm_b);
    const int exponent_c = scale_exponent(norm_c);
    const Eigen::MatrixXd scaled_b = b * std::ldexp(1.0, exponent_b);
    const Eigen::MatrixXd scaled_c = c * std::ldexp(1.0, exponent_c);
    const Eigen::MatrixXd m = a - scaled_b * scaled_c;
    // Each entry of m: the product rounded, then the difference: within 2u of |A| + |B||C|.
    const Eigen::MatrixXd y = a.cwiseAbs() + scaled_b.cwiseAbs() * scaled_c.cwiseAbs();
    const Characteristic shifted = characteristic(m, y, 2.0 * kUnitRoundoff);
    for (int k = 0; k < n; ++k) {
      const double difference = shifted.coefficients[k] - den.coefficients[k];
      const double bound = shifted.bound[k] + den.bound[k] +
                           kUnitRoundoff * (std::abs(shifted.coefficients[k]) + std::abs(den.coefficients[k]));
      result.numerator[k] = std::isfinite(bound) && std::abs(difference) <= bound
                                ? 0.0
                                : std::ldexp(difference, -(exponent_b + exponent_c));
    }
  }
  for (int k = 0; k <= n; ++k) result.numerator[k] += d * den.coefficients[k];
  return result;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Parser: recursive descent over the token list, appending nodes in post-order.

class ModelExpression::Parser {
 public:
  explicit Parser(ModelExpression& expression) : e_(expression) {}

  void parse() {
    const std::string_view text = e_.text_;
    if (text.size() > static_cast<std::size_t>(kMaxLength)) {
      fail(kMaxLength + 1, fmt::format("the text is longer than {} characters", kMaxLength));
    }
    lex(text);
    if (tokens_.front().kind == TokenKind::kEnd) fail(1, "empty expression");
    e_.start_ = tokens_.front().position;
    const Token& first = tokens_.front();
    const bool call = tokens_.size() > 2 && tokens_[1].kind == TokenKind::kLeftParen;
    if (first.kind == TokenKind::kName && first.text == "zpk" && call) {
      parse_zpk();
    } else if (first.kind == TokenKind::kName && first.text == "ss" && call) {
      parse_ss();
    } else {
      e_.form_ = Form::kRational;
      e_.rational_ = entry(kRationalContext);
      const Token& rest = peek();
      if (rest.kind == TokenKind::kRightParen) fail(rest.position, "unbalanced parenthesis: ')' has no matching '('");
      if (rest.kind != TokenKind::kEnd) fail(rest.position, fmt::format("unexpected {}", describe(rest)));
    }
  }

 private:
  // Where a subexpression stands: what it may contain, and its name in messages.
  struct Context {
    bool allow_s;
    bool allow_imaginary;
    bool in_list;             // entries separated by ',' (the hint for a missing operator)
    std::string_view where;   // "zpk zeros", "the ss matrix A", ...
  };
  static constexpr Context kRationalContext{true, false, false, ""};

  // Counts one level of nesting for as long as it lives.
  class Nest {
   public:
    Nest(Parser& parser, int position) : parser_(parser) {
      if (++parser_.depth_ > kMaxDepth) parser_.fail(position, fmt::format("nesting deeper than {} levels", kMaxDepth));
    }
    ~Nest() { --parser_.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;

   private:
    Parser& parser_;
  };

  [[noreturn]] void fail(int position, std::string_view reason) const { e_.throw_at(position, reason); }

  const Token& peek() const { return tokens_[next_]; }
  const Token& advance() {
    const Token& token = tokens_[next_];
    if (token.kind != TokenKind::kEnd) ++next_;
    return token;
  }

  void lex(std::string_view text) {
    const std::size_t n = text.size();
    std::size_t i = 0;
    const auto push = [&](TokenKind kind, std::size_t begin, std::size_t end, double value) {
      tokens_.push_back(Token{kind, static_cast<int>(begin) + 1, text.substr(begin, end - begin), value});
    };
    while (i < n) {
      const char c = text[i];
      if (c == ' ' || c == '\t') {
        ++i;
        continue;
      }
      if (is_digit(c) || (c == '.' && i + 1 < n && is_digit(text[i + 1]))) {
        std::size_t end = i;
        while (end < n && is_digit(text[end])) ++end;
        if (end < n && text[end] == '.') {
          ++end;
          while (end < n && is_digit(text[end])) ++end;
        }
        if (end < n && (text[end] == 'e' || text[end] == 'E')) {
          std::size_t digits = end + 1;
          if (digits < n && (text[digits] == '+' || text[digits] == '-')) ++digits;
          if (digits < n && is_digit(text[digits])) {
            end = digits;
            while (end < n && is_digit(text[end])) ++end;
          }
        }
        double value = 0.0;
        const auto [stop, error] = std::from_chars(text.data() + i, text.data() + end, value);
        if (error != std::errc() || stop != text.data() + end || !std::isfinite(value)) {
          fail(static_cast<int>(i) + 1,
               fmt::format("the number '{}' is outside the range of double", text.substr(i, end - i)));
        }
        // 4j, 1.5i: an imaginary literal, where the letter does not begin a longer name.
        if (end < n && (text[end] == 'j' || text[end] == 'i') && (end + 1 >= n || !is_name_char(text[end + 1]))) {
          push(TokenKind::kImaginary, i, end + 1, value);
          i = end + 1;
        } else {
          push(TokenKind::kNumber, i, end, value);
          i = end;
        }
        continue;
      }
      if (is_name_start(c)) {
        std::size_t end = i;
        while (end < n && is_name_char(text[end])) ++end;
        const bool unit = end - i == 1 && c == 'j';  // bare j: the imaginary unit
        push(unit ? TokenKind::kImaginary : TokenKind::kName, i, end, 1.0);
        i = end;
        continue;
      }
      TokenKind kind = TokenKind::kEnd;
      switch (c) {
        case '+': kind = TokenKind::kPlus; break;
        case '-': kind = TokenKind::kMinus; break;
        case '*': kind = TokenKind::kStar; break;
        case '/': kind = TokenKind::kSlash; break;
        case '^': kind = TokenKind::kCaret; break;
        case '(': kind = TokenKind::kLeftParen; break;
        case ')': kind = TokenKind::kRightParen; break;
        case '[': kind = TokenKind::kLeftBracket; break;
        case ']': kind = TokenKind::kRightBracket; break;
        case ',': kind = TokenKind::kComma; break;
        case ';': kind = TokenKind::kSemicolon; break;
        default:
          fail(static_cast<int>(i) + 1, fmt::format("unexpected character {}", describe_character(text, i)));
      }
      push(kind, i, i + 1, 0.0);
      ++i;
    }
    tokens_.push_back(Token{TokenKind::kEnd, static_cast<int>(n) + 1, std::string_view(), 0.0});
  }

  int push(const Node& node) {
    e_.nodes_.push_back(node);
    return static_cast<int>(e_.nodes_.size()) - 1;
  }
  int binary(Node::Kind kind, int left, int right, int position) {
    Node node;
    node.kind = kind;
    node.left = left;
    node.right = right;
    node.position = position;
    node.has_s = e_.nodes_[left].has_s || e_.nodes_[right].has_s;
    return push(node);
  }

  // One complete subexpression, its nodes contiguous.
  Span entry(const Context& context) {
    Span span;
    span.first = static_cast<int>(e_.nodes_.size());
    span.position = peek().position;
    span.last = expression(context);
    return span;
  }

  int expression(const Context& context) {
    int left = term(context);
    while (peek().kind == TokenKind::kPlus || peek().kind == TokenKind::kMinus) {
      const Token& op = advance();
      const int right = term(context);
      left = binary(op.kind == TokenKind::kPlus ? Node::Kind::kAdd : Node::Kind::kSubtract, left, right, op.position);
    }
    return left;
  }

  int term(const Context& context) {
    int left = unary(context);
    for (;;) {
      check_operator(context);
      if (peek().kind != TokenKind::kStar && peek().kind != TokenKind::kSlash) return left;
      const Token& op = advance();
      const int right = unary(context);
      left = binary(op.kind == TokenKind::kStar ? Node::Kind::kMultiply : Node::Kind::kDivide, left, right, op.position);
    }
  }

  // After an operand: another operand straight after it (2s, (s+1)(s+2), k(s+1)) is a
  // missing operator, not an implicit product.
  void check_operator(const Context& context) {
    const Token& token = peek();
    if (!starts_operand(token.kind)) return;
    const Token& before = tokens_[next_ - 1];
    const auto shown = [](const Token& t) {
      return t.kind == TokenKind::kLeftParen || t.kind == TokenKind::kRightParen ? std::string("(...)")
                                                                                  : std::string(t.text);
    };
    const std::string product = fmt::format("{}*{}", shown(before), shown(token));
    if (context.in_list) {
      fail(token.position, fmt::format("missing operator or ',': write {}, {} for two entries or {} for a product",
                                       shown(before), shown(token), product));
    }
    fail(token.position, fmt::format("missing operator: write {}", product));
  }

  int unary(const Context& context) {
    const Token& token = peek();
    if (token.kind != TokenKind::kPlus && token.kind != TokenKind::kMinus) return power(context);
    const Nest nest(*this, token.position);
    advance();
    const int operand = unary(context);
    if (token.kind == TokenKind::kPlus) return operand;
    Node node;
    node.kind = Node::Kind::kNegate;
    node.left = operand;
    node.position = token.position;
    node.has_s = e_.nodes_[operand].has_s;
    return push(node);
  }

  // Left-associative, as MATLAB's ^: s^2^3 = (s^2)^3 = s^6, 2^3^2 = 64.
  int power(const Context& context) {
    int base = primary(context);
    while (peek().kind == TokenKind::kCaret) {
      const Token& caret = advance();
      Node node;
      node.kind = Node::Kind::kPower;
      node.left = base;
      node.index = exponent();
      node.position = caret.position;
      node.has_s = e_.nodes_[base].has_s;
      base = push(node);
    }
    return base;
  }

  // ['-' | '+'] INTEGER: an integer literal, so that the degree of the result does not
  // depend on parameter values. A further '^' applies to the power (power() loops).
  int exponent() {
    const Token& first = peek();
    const Nest nest(*this, first.position);
    int sign = 1;
    if (first.kind == TokenKind::kMinus || first.kind == TokenKind::kPlus) {
      sign = first.kind == TokenKind::kMinus ? -1 : 1;
      advance();
    }
    const Token& literal = advance();
    bool integer = literal.kind == TokenKind::kNumber;
    for (const char c : literal.text) integer = integer && is_digit(c);
    if (!integer) fail(literal.position, "the exponent must be an integer literal (e.g. s^2, s^-1)");
    const auto too_large = [&] {
      fail(first.position, fmt::format("exponent magnitude above {}", kMaxExponent));
    };
    long long magnitude = 0;
    for (const char c : literal.text) {
      magnitude = 10 * magnitude + (c - '0');
      if (magnitude > 1000) magnitude = 1000;  // refused below; no overflow on long literals
    }
    if (magnitude > kMaxExponent) too_large();
    return sign * static_cast<int>(magnitude);
  }

  int primary(const Context& context) {
    const Token& token = advance();
    Node node;
    node.position = token.position;
    switch (token.kind) {
      case TokenKind::kNumber:
        node.kind = Node::Kind::kNumber;
        node.value = token.value;
        return push(node);
      case TokenKind::kImaginary:
        if (!context.allow_imaginary) {
          fail(token.position,
               fmt::format("the imaginary number '{}' is allowed only in zpk zero and pole lists", token.text));
        }
        node.kind = Node::Kind::kImaginary;
        node.value = token.value;
        return push(node);
      case TokenKind::kName:
        if (token.text == "s") {
          if (!context.allow_s) {
            fail(token.position, fmt::format("the Laplace variable s cannot appear in {}", context.where));
          }
          node.kind = Node::Kind::kS;
          node.has_s = true;
          return push(node);
        }
        if (token.text == "pi") {
          node.kind = Node::Kind::kNumber;
          node.value = std::numbers::pi;
          return push(node);
        }
        if ((token.text == "zpk" || token.text == "ss") && peek().kind == TokenKind::kLeftParen) {
          fail(token.position, fmt::format("{}(...) must be the whole expression", token.text));
        }
        node.kind = Node::Kind::kName;
        node.index = name_index(token);
        return push(node);
      case TokenKind::kLeftParen: {
        const Nest nest(*this, token.position);
        const int inner = expression(context);
        const Token& close = peek();
        if (close.kind == TokenKind::kRightParen) {
          advance();
          return inner;
        }
        if (close.kind == TokenKind::kEnd) {
          fail(close.position,
               fmt::format("unbalanced parenthesis: the '(' at position {} is not closed", token.position));
        }
        fail(close.position, fmt::format("unbalanced parenthesis: the '(' at position {} is not closed before {}",
                                         token.position, describe(close)));
      }
      case TokenKind::kEnd:
        fail(token.position, "unexpected end of the text: expected a number, a name or '('");
      default:
        fail(token.position, fmt::format("unexpected {}: expected a number, a name or '('", describe(token)));
    }
  }

  int name_index(const Token& token) {
    for (std::size_t i = 0; i < e_.names_.size(); ++i) {
      if (e_.names_[i].name == token.text) return static_cast<int>(i);
    }
    e_.names_.push_back(NameUse{std::string(token.text), token.position});
    return static_cast<int>(e_.names_.size()) - 1;
  }

  // After argument `index` (1-based) of `count` of zpk(...) or ss(...) opened at `open`.
  void argument_end(const Token& open, int index, int count, std::string_view signature) {
    const Token& token = peek();
    const bool last = index == count;
    if (token.kind == (last ? TokenKind::kRightParen : TokenKind::kComma)) {
      advance();
      return;
    }
    if (token.kind == TokenKind::kComma) fail(token.position, fmt::format("too many arguments: {}", signature));
    if (token.kind == TokenKind::kRightParen) fail(token.position, fmt::format("too few arguments: {}", signature));
    if (token.kind == TokenKind::kEnd) {
      fail(token.position, fmt::format("unbalanced parenthesis: the '(' at position {} is not closed", open.position));
    }
    fail(token.position, fmt::format("unexpected {}: expected {}", describe(token), last ? "')'" : "','"));
  }

  void expect_end(std::string_view form) {
    const Token& token = peek();
    if (token.kind != TokenKind::kEnd) {
      fail(token.position,
           fmt::format("unexpected {} after {}(...), which must be the whole expression", describe(token), form));
    }
  }

  void parse_zpk() {
    e_.form_ = Form::kZpk;
    advance();
    const Token& open = advance();
    constexpr std::string_view kSignature = "zpk(ZEROS, POLES, GAIN)";
    e_.zeros_ = list(Context{false, true, true, "zpk zeros"});
    argument_end(open, 1, 3, kSignature);
    e_.poles_ = list(Context{false, true, true, "zpk poles"});
    argument_end(open, 2, 3, kSignature);
    e_.gain_ = entry(Context{false, false, false, "the zpk gain"});
    argument_end(open, 3, 3, kSignature);
    expect_end("zpk");
  }

  // '[' [entry (',' entry)*] ']'
  std::vector<Span> list(const Context& context) {
    const Token& open = peek();
    if (open.kind != TokenKind::kLeftBracket) {
      fail(open.position, fmt::format("expected '[': {} are a bracketed list such as [-1, -2] or []", context.where));
    }
    advance();
    const Nest nest(*this, open.position);
    std::vector<Span> entries;
    if (peek().kind == TokenKind::kRightBracket) {
      advance();
      return entries;
    }
    for (;;) {
      entries.push_back(entry(context));
      const Token& token = advance();
      if (token.kind == TokenKind::kComma) continue;
      if (token.kind == TokenKind::kRightBracket) break;
      if (token.kind == TokenKind::kEnd) {
        fail(token.position, fmt::format("unbalanced bracket: the '[' at position {} is not closed", open.position));
      }
      if (token.kind == TokenKind::kSemicolon) fail(token.position, "unexpected ';': separate zpk entries with ','");
      fail(token.position, fmt::format("unexpected {}: expected ',' or ']'", describe(token)));
    }
    if (entries.size() > static_cast<std::size_t>(kMaxDegree)) {
      fail(open.position, fmt::format("{} {}: at most {} (the degree is limited to {})", entries.size(),
                                      context.where, kMaxDegree, kMaxDegree));
    }
    return entries;
  }

  struct Matrix {
    std::vector<Span> entries;  // row-major
    int rows = 0;
    int cols = 0;
    int position = 0;
  };

  // '[' [row (';' row)*] ']' with row = entry (',' entry)*, or one entry without brackets.
  Matrix matrix(const Context& context, std::string_view name) {
    Matrix result;
    const Token& open = peek();
    result.position = open.position;
    if (open.kind != TokenKind::kLeftBracket) {
      Context scalar = context;
      scalar.in_list = false;  // no ',' can follow inside this argument
      result.entries.push_back(entry(scalar));
      result.rows = result.cols = 1;
      return result;
    }
    advance();
    const Nest nest(*this, open.position);
    if (peek().kind == TokenKind::kRightBracket) {
      advance();
      return result;
    }
    for (;;) {
      const int row_position = peek().position;
      int count = 0;
      const Token* token = nullptr;
      for (;;) {
        result.entries.push_back(entry(context));
        ++count;
        token = &advance();
        if (token->kind != TokenKind::kComma) break;
      }
      if (result.rows == 0) {
        result.cols = count;
      } else if (count != result.cols) {
        fail(row_position, fmt::format("ragged rows in {}: row {} has {} {}, row 1 has {}", name, result.rows + 1,
                                       count, count == 1 ? "entry" : "entries", result.cols));
      }
      ++result.rows;
      if (token->kind == TokenKind::kSemicolon) continue;
      if (token->kind == TokenKind::kRightBracket) return result;
      if (token->kind == TokenKind::kEnd) {
        fail(token->position, fmt::format("unbalanced bracket: the '[' at position {} is not closed", open.position));
      }
      fail(token->position, fmt::format("unexpected {}: expected ',', ';' or ']'", describe(*token)));
    }
  }

  void parse_ss() {
    e_.form_ = Form::kStateSpace;
    advance();
    const Token& open = advance();
    constexpr std::string_view kSignature = "ss(A, B, C, D)";
    const Matrix a = matrix(Context{false, false, true, "the ss matrix A"}, "A");
    argument_end(open, 1, 4, kSignature);
    const Matrix b = matrix(Context{false, false, true, "the ss matrix B"}, "B");
    argument_end(open, 2, 4, kSignature);
    const Matrix c = matrix(Context{false, false, true, "the ss matrix C"}, "C");
    argument_end(open, 3, 4, kSignature);
    const Matrix d = matrix(Context{false, false, true, "the ss matrix D"}, "D");
    argument_end(open, 4, 4, kSignature);
    expect_end("ss");

    const int n = a.rows;
    if (a.rows != a.cols) fail(a.position, fmt::format("A is {}x{}; it must be square", a.rows, a.cols));
    if (n == 0) fail(a.position, "A is empty; it must be n x n with n >= 1");
    if (n > kMaxDegree) fail(a.position, fmt::format("A is {}x{}; at most {} states", n, n, kMaxDegree));
    if (b.rows != n || b.cols != 1) {
      fail(b.position, fmt::format("B is {}x{}; with A {}x{} it must be {}x1 (single input)", b.rows, b.cols, n, n, n));
    }
    if (c.rows != 1 || c.cols != n) {
      fail(c.position, fmt::format("C is {}x{}; with A {}x{} it must be 1x{} (single output)", c.rows, c.cols, n, n, n));
    }
    if (d.rows != 1 || d.cols != 1) {
      fail(d.position, fmt::format("D is {}x{}; it must be 1x1 (single input, single output)", d.rows, d.cols));
    }
    e_.states_ = n;
    e_.a_ = a.entries;
    e_.b_ = b.entries;
    e_.c_ = c.entries;
    e_.d_ = d.entries;
  }

  ModelExpression& e_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  int depth_ = 0;
};

// ---------------------------------------------------------------------------------------
// Evaluator: one pass over a span's nodes in order (children first), no recursion.

class ModelExpression::Evaluator {
 public:
  // For subexpressions without parameter names only (folding at parsing).
  explicit Evaluator(const ModelExpression& expression) : e_(expression) {}

  Evaluator(const ModelExpression& expression, const Values& value) : e_(expression) {
    names_.reserve(e_.names_.size());
    for (const NameUse& use : e_.names_) {
      const double x = value(use.name);
      if (!std::isfinite(x)) fail(use.position, fmt::format("parameter '{}' is {}; it must be finite", use.name, x));
      names_.push_back(x);
    }
  }

  double real(const Span& span) {
    real_.resize(static_cast<std::size_t>(span.last - span.first) + 1);
    for (int i = span.first; i <= span.last; ++i) {
      const Node& node = e_.nodes_[i];
      const double left = node.left >= 0 ? real_[node.left - span.first] : 0.0;
      const double right = node.right >= 0 ? real_[node.right - span.first] : 0.0;
      real_[i - span.first] = scalar_node(node, left, right);
    }
    return real_.back();
  }

  Complex complex(const Span& span) {
    complex_.resize(static_cast<std::size_t>(span.last - span.first) + 1);
    for (int i = span.first; i <= span.last; ++i) {
      const Node& node = e_.nodes_[i];
      const Complex left = node.left >= 0 ? complex_[node.left - span.first] : Complex();
      const Complex right = node.right >= 0 ? complex_[node.right - span.first] : Complex();
      complex_[i - span.first] = scalar_node(node, left, right);
    }
    return complex_.back();
  }

  // `folded`: values of subexpressions inside `span` computed before (in node order).
  TransferFunction rational(const Span& span, std::span<const FoldedRational> folded = {}) {
    const auto count = static_cast<std::size_t>(span.last - span.first) + 1;
    real_.assign(count, 0.0);
    std::vector<std::optional<Rational>> rational(count);
    std::size_t next_folded = 0;
    // Each node is the child of one parent only, so its value may be moved out.
    const auto take = [&](int child) -> Rational {
      const auto k = static_cast<std::size_t>(child - span.first);
      if (e_.nodes_[child].has_s) return std::move(*rational[k]);
      return Rational{Polynomial{real_[k]}, Polynomial{1.0}};
    };
    for (int i = span.first; i <= span.last; ++i) {
      if (next_folded < folded.size() && folded[next_folded].first == i) {
        const FoldedRational& f = folded[next_folded++];
        rational[static_cast<std::size_t>(f.root - span.first)] = Rational{f.num, f.den};
        i = f.root;
        continue;
      }
      const Node& node = e_.nodes_[i];
      const auto k = static_cast<std::size_t>(i - span.first);
      if (!node.has_s) {
        const double left = node.left >= 0 ? real_[node.left - span.first] : 0.0;
        const double right = node.right >= 0 ? real_[node.right - span.first] : 0.0;
        real_[k] = scalar_node(node, left, right);
        continue;
      }
      Rational value;
      switch (node.kind) {
        case Node::Kind::kS:
          value = Rational{Polynomial{0.0, 1.0}, Polynomial{1.0}};
          break;
        case Node::Kind::kNegate:
          value = take(node.left);
          value.num = value.num * -1.0;
          break;
        case Node::Kind::kAdd: {
          Rational a = take(node.left);
          value = add(std::move(a), take(node.right));
          break;
        }
        case Node::Kind::kSubtract: {
          // a - b as a + (-b): negation is exact, so this is na db - nb da bit for bit.
          Rational a = take(node.left);
          Rational b = take(node.right);
          b.num = b.num * -1.0;
          value = add(std::move(a), std::move(b));
          break;
        }
        case Node::Kind::kMultiply: {
          const Rational a = take(node.left);
          const Rational b = take(node.right);
          value = Rational{a.num * b.num, a.den * b.den};
          break;
        }
        case Node::Kind::kDivide: {
          const Rational a = take(node.left);
          const Rational b = take(node.right);
          if (b.num.is_zero()) {
            fail(node.position, e_.nodes_[node.right].has_s
                                    ? "division by zero: the divisor evaluates to the zero polynomial"
                                    : "division by zero: the divisor evaluates to 0");
          }
          value = Rational{a.num * b.den, a.den * b.num};
          break;
        }
        case Node::Kind::kPower: {
          Rational a = take(node.left);
          int e = node.index;
          if (e < 0) {
            if (a.num.is_zero()) {
              fail(node.position,
                   "division by zero: a negative power of an expression that evaluates to the zero polynomial");
            }
            std::swap(a.num, a.den);
            e = -e;
          }
          value = Rational{power(a.num, e, node.position), power(a.den, e, node.position)};
          break;
        }
        case Node::Kind::kNumber:
        case Node::Kind::kImaginary:
        case Node::Kind::kName:
          throw std::logic_error("model_expression: a leaf without s marked as containing s");
      }
      value.num = std::move(value.num).trimmed();
      value.den = std::move(value.den).trimmed();
      check(value.num, node.position);
      check(value.den, node.position);
      if (value.den.is_zero()) fail(node.position, "zero denominator: its coefficients underflow to 0");
      rational[k] = std::move(value);
    }
    Rational result = take(span.last);
    return TransferFunction(std::move(result.num), std::move(result.den));
  }

 private:
  struct Rational {
    Polynomial num, den;
  };

  [[noreturn]] void fail(int position, std::string_view reason) const { e_.throw_at(position, reason); }

  // One node of a subexpression without s, in real (zpk gains, ss entries, constants) or
  // complex (zpk zeros and poles) arithmetic.
  template <typename T>
  T scalar_node(const Node& node, T left, T right) const {
    T value{};
    switch (node.kind) {
      case Node::Kind::kNumber: value = T(node.value); break;
      case Node::Kind::kImaginary:
        if constexpr (std::is_same_v<T, Complex>) {
          value = Complex(0.0, node.value);
          break;
        } else {
          throw std::logic_error("model_expression: an imaginary number in a real expression");
        }
      case Node::Kind::kName: value = T(names_[node.index]); break;
      case Node::Kind::kNegate: value = -left; break;
      case Node::Kind::kAdd: value = left + right; break;
      case Node::Kind::kSubtract: value = left - right; break;
      case Node::Kind::kMultiply: value = left * right; break;
      case Node::Kind::kDivide:
        if (right == T()) fail(node.position, "division by zero: the divisor evaluates to 0");
        value = left / right;
        break;
      case Node::Kind::kPower: {
        if (node.index < 0 && left == T()) {
          fail(node.position, "division by zero: a negative power of an expression that evaluates to 0");
        }
        // Repeated products in order, as for polynomials (so 1.1^3 is (1.1 * 1.1) * 1.1).
        T product = T(1.0);
        for (int k = 0; k < std::abs(node.index); ++k) product *= left;
        value = node.index < 0 ? T(1.0) / product : product;
        break;
      }
      case Node::Kind::kS: throw std::logic_error("model_expression: s in an expression without s");
    }
    if (!std::isfinite(std::real(value)) || !std::isfinite(std::imag(value))) {
      fail(node.position, "overflow: the value is not finite");
    }
    return value;
  }

  // a + b; the common denominator when the two are equal coefficient by coefficient
  // (value equality: 0 and -0 agree), so that s + 100 keeps the denominator 1.
  static Rational add(Rational a, Rational b) {
    if (a.den.coefficients() == b.den.coefficients()) return Rational{a.num + b.num, std::move(a.den)};
    return Rational{a.num * b.den + b.num * a.den, a.den * b.den};
  }

  Polynomial power(const Polynomial& p, int exponent, int position) const {
    Polynomial result{1.0};
    for (int k = 0; k < exponent; ++k) {
      result = result * p;
      if (result.size_minus_one() > kMaxDegree) degree_error(result, position);
    }
    return result;
  }

  void check(const Polynomial& p, int position) const {
    for (const double c : p.coefficients()) {
      if (!std::isfinite(c)) fail(position, "overflow: a coefficient is not finite");
    }
    if (p.degree() > kMaxDegree) degree_error(p, position);
  }

  [[noreturn]] void degree_error(const Polynomial& p, int position) const {
    fail(position, fmt::format("degree above {} (degree {})", kMaxDegree, p.size_minus_one()));
  }

  const ModelExpression& e_;
  std::vector<double> names_;
  std::vector<double> real_;
  std::vector<Complex> complex_;
};

// ---------------------------------------------------------------------------------------

namespace {

// Matches each complex entry with an unmatched conjugate (within 1e-12 of its magnitude)
// and makes the pair exactly conjugate, so that prod (s - z) has real coefficients up to
// rounding that from_roots discards.
template <typename Fail>
void pair_conjugates(std::vector<Complex>& values, const std::vector<int>& positions, std::string_view what,
                     const Fail& fail) {
  std::vector<bool> matched(values.size(), false);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (matched[i] || values[i].imag() == 0.0) continue;
    const Complex wanted = std::conj(values[i]);
    bool found = false;
    for (std::size_t j = i + 1; j < values.size() && !found; ++j) {
      if (!matched[j] && values[j].imag() != 0.0 && std::abs(values[j] - wanted) <= 1e-12 * std::abs(values[i])) {
        matched[j] = found = true;
        values[j] = wanted;
      }
    }
    if (!found) {
      fail(positions[i], fmt::format("the zpk {} {} (entry {}) has no complex-conjugate partner (within 1e-12 of its "
                                     "magnitude)",
                                     what, format_complex(values[i]), i + 1));
    }
  }
}

bool all_finite(const std::vector<double>& values) {
  for (const double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

ModelExpression ModelExpression::parse(std::string_view text, std::string_view label) {
  ModelExpression expression;
  expression.text_ = std::string(text);
  expression.label_ = std::string(label);
  Parser(expression).parse();
  if (expression.form_ == Form::kRational) expression.fold_constant_subexpressions();
  return expression;
}

void ModelExpression::fold_constant_subexpressions() {
  // Post-order: a node's subtree is [first[i], i], its left child's subtree first.
  const std::size_t n = nodes_.size();
  std::vector<int> first(n), parent(n, -1);
  std::vector<char> has_name(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = nodes_[i];
    first[i] = node.left >= 0 ? first[static_cast<std::size_t>(node.left)] : static_cast<int>(i);
    has_name[i] = node.kind == Node::Kind::kName;
    for (const int child : {node.left, node.right}) {
      if (child < 0) continue;
      has_name[i] = has_name[i] || has_name[static_cast<std::size_t>(child)];
      parent[static_cast<std::size_t>(child)] = static_cast<int>(i);
    }
  }
  for (int i = rational_.first; i <= rational_.last; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const bool largest = parent[k] < 0 || has_name[static_cast<std::size_t>(parent[k])];
    if (!nodes_[k].has_s || has_name[k] || !largest || first[k] == i) continue;  // leaves: nothing to save
    try {
      TransferFunction value = Evaluator(*this).rational(Span{first[k], i, 0});
      folded_.push_back(FoldedRational{first[k], i, value.numerator(), value.denominator()});
    } catch (const InputError&) {
      // Not folded: evaluation reports it, with the same message, at every point.
    }
  }
}

std::string ModelExpression::message_at(int position, std::string_view reason) const {
  const std::string_view text = text_;
  if (text.size() > kQuotedLength) {
    return fmt::format("{} \"{}...\" ({} characters): position {}: {}", label_, text.substr(0, kQuotedStart),
                       text.size(), position, reason);
  }
  return fmt::format("{} \"{}\": position {}: {}", label_, text, position, reason);
}

void ModelExpression::throw_at(int position, std::string_view reason) const {
  throw InputError(message_at(position, reason));
}

TransferFunction ModelExpression::transfer_function(const Values& value) const {
  switch (form_) {
    case Form::kRational:
      return Evaluator(*this, value).rational(rational_, folded_);
    case Form::kZpk: {
      Evaluator evaluator(*this, value);
      const auto roots = [&](const std::vector<Span>& spans, std::string_view what) {
        std::vector<Complex> values;
        std::vector<int> positions;
        for (const Span& span : spans) {
          values.push_back(evaluator.complex(span));
          positions.push_back(span.position);
        }
        pair_conjugates(values, positions, what, [this](int p, std::string_view r) { throw_at(p, r); });
        return values;
      };
      const std::vector<Complex> zeros = roots(zeros_, "zero");
      const std::vector<Complex> poles = roots(poles_, "pole");
      const double gain = evaluator.real(gain_);
      Polynomial num = Polynomial::from_roots(zeros) * gain;
      Polynomial den = Polynomial::from_roots(poles);
      if (!all_finite(num.coefficients()) || !all_finite(den.coefficients())) {
        throw_at(start_, "overflow: a coefficient of the transfer function is not finite");
      }
      return TransferFunction(std::move(num), std::move(den));
    }
    case Form::kStateSpace: {
      const StateSpace model = state_space(value);
      Polynomials p = ss_polynomials(model.a(), model.b(), model.c(), model.d()(0, 0));
      if (!all_finite(p.numerator) || !all_finite(p.denominator)) {
        throw_at(start_, "overflow: a coefficient of the transfer function is not finite");
      }
      return TransferFunction(Polynomial(std::move(p.numerator)), Polynomial(std::move(p.denominator)));
    }
  }
  throw std::logic_error("model_expression: unknown form");
}

StateSpace ModelExpression::state_space(const Values& value) const {
  if (form_ == Form::kStateSpace) {
    Evaluator evaluator(*this, value);
    const auto fill = [&](const std::vector<Span>& spans, Eigen::Index rows, Eigen::Index cols) {
      Eigen::MatrixXd m(rows, cols);
      for (Eigen::Index i = 0; i < rows; ++i) {
        for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = evaluator.real(spans[i * cols + j]);
      }
      return m;
    };
    const Eigen::Index n = states_;
    Eigen::MatrixXd a = fill(a_, n, n);
    Eigen::MatrixXd b = fill(b_, n, 1);
    Eigen::MatrixXd c = fill(c_, 1, n);
    Eigen::MatrixXd d = fill(d_, 1, 1);
    return StateSpace(std::move(a), std::move(b), std::move(c), std::move(d));
  }
  const TransferFunction tf = transfer_function(value);
  if (!tf.is_proper()) {
    throw_at(start_, fmt::format("improper: numerator degree {} > denominator degree {}", tf.numerator().degree(),
                                 tf.denominator().degree()));
  }
  return StateSpace::from_transfer_function(tf);
}

}  // namespace ctrlsweep
