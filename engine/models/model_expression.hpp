#pragma once
// ModelExpression: a plant or controller as a user writes it for a sweep, parsed once and
// evaluated at many parameter values into a TransferFunction (and a StateSpace).
//
// Three forms (spaces and tabs are allowed between any two tokens):
//   rational  a rational expression in the Laplace variable s: decimal numbers (2, 0.5,
//             1e-3, .5), names [A-Za-z_][A-Za-z0-9_]*, + - * /, unary + and -, parentheses,
//             and ^ with a signed integer-literal exponent (s^2, (s+1)^-1; left-associative
//             as MATLAB's, and tighter than unary minus: -s^2 = -(s^2), 2^-1 = 0.5,
//             2^3^2 = 64). `pi` is
//             the constant; every other name except s and j is a parameter (i included).
//             Juxtaposition is an error, not a product (2s: "write 2*s").
//             Example: wn^2/(s^2 + 2*zeta*wn*s + wn^2).
//   zpk       zpk(ZEROS, POLES, GAIN), e.g. zpk([-1], [-2, -3+4j, -3-4j], 10): ZEROS and
//             POLES are bracketed comma lists (maybe empty) of complex expressions without
//             s (imaginary literals 4j, 1.5i, bare j); GAIN is real. Complex entries must
//             come in conjugate pairs. The function is GAIN prod(s - z) / prod(s - p).
//   ss        ss(A, B, C, D) in MATLAB matrix syntax, rows separated by ';' and entries by
//             ',' (a scalar may go without brackets): ss([0, 1; -2, -3], [0; 1], [1, 0], 0).
//             Single input, single output: A n x n (1 <= n <= 100), B n x 1, C 1 x n, D 1 x 1.
//
// Arithmetic of the rational form (MATLAB's tf arithmetic, no cancellation of common
// factors, since a cancelled mode still matters inside a feedback loop): a value with s is
// a pair num/den of Polynomials; a/b = (na db)/(da nb), a*b = (na nb)/(da db),
// a + b = (na db + nb da)/(da db), or (na + nb)/d when the two denominators are
// coefficient-wise equal (so s + 100 has den exactly 1). Subexpressions without s are
// evaluated as doubles first, as MATLAB evaluates them before any tf arithmetic (1/2*s is
// 0.5 s over 1). Products with an exact 1 are exact, so kc*(s+3.5)/(s+2.5) gives num
// {3.5 kc, kc}, den {2.5, 1} bit for bit.
//
// Errors: every problem, at parsing or at evaluation, throws InputError with the message
// message_at(position, reason): `plant "k/(s+a": position 7: unbalanced parenthesis ...`,
// the 1-based character position of the offending token (one past the end for a missing
// one). Limits: at most 4096 characters, nesting at most 100 levels deep (parentheses,
// brackets, unary signs and chained exponents), exponents of magnitude at most 64, every
// intermediate numerator and denominator of degree at most 100.
//
// Value type; evaluation is const and keeps no state, so one parsed expression may be
// evaluated from several threads at once. Evaluation walks the parsed tree (nodes in
// post-order, a loop without recursion) and never parses again; subexpressions with s but
// without parameters are evaluated once, at parsing.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/models/state_space.hpp"
#include "engine/models/transfer_function.hpp"

namespace ctrlsweep {

// A parameter name and the 1-based character position of its first use.
struct NameUse {
  std::string name;
  int position = 0;

  bool operator==(const NameUse&) const = default;
};

class ModelExpression {
 public:
  enum class Form { kRational, kZpk, kStateSpace };
  // The value of each parameter name, called once per name per evaluation.
  using Values = std::function<double(std::string_view name)>;

  // Parses `text`; `label` (e.g. "plant") names it in messages. Throws InputError for
  // every syntax error, for s or an imaginary number where it is not allowed, and for
  // ss matrices of the wrong or ragged dimensions.
  static ModelExpression parse(std::string_view text, std::string_view label);

  Form form() const { return form_; }
  const std::string& text() const { return text_; }
  const std::string& label() const { return label_; }
  // Every parameter name used (not s, j or pi), in order of first use, no duplicates.
  const std::vector<NameUse>& names() const { return names_; }

  // The function at the given parameter values: value(name) is called once for each of
  // names(), in that order (exceptions it throws pass through). Throws InputError for a
  // value that is NaN or infinite, a division by zero (a divisor that evaluates to 0 or to
  // the zero polynomial, at the '/' or '^'), an overflow to a non-finite coefficient, a
  // degree above 100, a zero denominator, and zpk complex entries without a conjugate
  // partner. An improper function is no error here (TransferFunction::is_proper).
  // For ss: C (sI - A)^{-1} B + D with den = det(sI - A) (monic) and num =
  // det(sI - A + BC) - det(sI - A) + D det(sI - A), each determinant by La Budde's method;
  // a coefficient of the difference no larger than its rounding-error bound is set to
  // exactly 0 (so a relative degree above one survives the cancellation).
  TransferFunction transfer_function(const Values& value) const;

  // ss: the realization as given. Rational and zpk: the controllable canonical realization
  // of transfer_function() (StateSpace::from_transfer_function); throws InputError when it
  // is improper ("improper: numerator degree N > denominator degree M").
  StateSpace state_space(const Values& value) const;

  // "<label> \"<text>\": position P: <reason>": the one format of every message about this
  // expression, for callers too (e.g. an unknown name, at names()[i].position). A text
  // above 256 characters is quoted by its first 100 and its length:
  // "<label> \"<first 100>...\" (N characters): position P: <reason>". Errors about the
  // whole result (improper, an ss overflow) are at the position of the first token.
  std::string message_at(int position, std::string_view reason) const;

  // Limits (see above), for callers that check texts before parsing them.
  static constexpr int kMaxLength = 4096;
  static constexpr int kMaxDepth = 100;
  static constexpr int kMaxExponent = 64;
  static constexpr int kMaxDegree = 100;

 private:
  class Parser;
  class Evaluator;

  // A node of the parsed tree; children precede their parents (post-order), so the nodes
  // of one subexpression are contiguous and end with its root.
  struct Node {
    enum class Kind : unsigned char {
      kNumber, kImaginary, kName, kS, kNegate, kAdd, kSubtract, kMultiply, kDivide, kPower
    };
    Kind kind = Kind::kNumber;
    bool has_s = false;  // the subtree contains s (else it is evaluated as a double)
    int left = -1;       // child node indices; kNegate and kPower use `left` only
    int right = -1;
    int position = 0;    // 1-based: the token, or the operator of a unary or binary node
    int index = 0;       // kName: index into names_; kPower: the exponent
    double value = 0.0;  // kNumber: the value; kImaginary: the imaginary part
  };
  // One subexpression: nodes [first, last], `last` its root; `position` its first token.
  struct Span {
    int first = 0;
    int last = -1;
    int position = 0;
  };

  // kRational: a largest subexpression with s and without parameter names (nodes [first,
  // root]), its value computed once at parsing, so that evaluation copies it instead of
  // redoing its polynomial products: (s+1)*(s+2) in kp/((s+1)*(s+2)) is the same at every
  // point. The value is what evaluation would compute, bit for bit; a subexpression whose
  // evaluation fails is not folded, so it fails at evaluation with the same message.
  struct FoldedRational {
    int first = 0;
    int root = 0;
    Polynomial num, den;
  };

  ModelExpression() = default;
  [[noreturn]] void throw_at(int position, std::string_view reason) const;
  void fold_constant_subexpressions();

  std::string text_;
  std::string label_;
  Form form_ = Form::kRational;
  int start_ = 1;  // position of the first token
  std::vector<NameUse> names_;
  std::vector<Node> nodes_;
  Span rational_;                    // kRational: the expression
  std::vector<FoldedRational> folded_;  // kRational: in node order
  std::vector<Span> zeros_, poles_;  // kZpk
  Span gain_;
  int states_ = 0;                   // kStateSpace: n; matrices row-major
  std::vector<Span> a_, b_, c_, d_;
};

}  // namespace ctrlsweep
