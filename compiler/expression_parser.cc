// A recursive-descent parser for residual expressions:
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := '-' unary | postfix
//   postfix := primary ('.' letters | '[' int ']' | '[' int? ':' int? ']')*
//   primary := number | name | type ':' name | name '(' (sum (',' sum)*)? ')' | '(' sum ')' | '[' sum (',' sum)* ']'
#include <cctype>
#include <cstdlib>

#include "compiler/expression.h"

namespace hmpc {
namespace compiler {
namespace {

struct SyntaxError {
  std::string message;
  int position;
};

class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  std::unique_ptr<Expression> ParseAll() {
    std::unique_ptr<Expression> e = Sum();
    Skip();
    if (pos_ < static_cast<int>(text_.size())) Fail(std::string("unexpected '") + text_[pos_] + "'");
    return e;
  }

 private:
  [[noreturn]] void Fail(const std::string& message) { throw SyntaxError{message, pos_}; }

  void Skip() {
    while (pos_ < static_cast<int>(text_.size()) && std::isspace(static_cast<unsigned char>(text_[pos_]))) pos_++;
  }
  bool Peek(char c) {
    Skip();
    return pos_ < static_cast<int>(text_.size()) && text_[pos_] == c;
  }
  bool Accept(char c) {
    if (!Peek(c)) return false;
    pos_++;
    return true;
  }
  void Expect(char c, const char* context) {
    if (!Accept(c)) {
      Skip();
      const std::string found = pos_ < static_cast<int>(text_.size()) ? std::string("'") + text_[pos_] + "'" : "the end";
      Fail(std::string("expected '") + c + "' " + context + ", found " + found);
    }
  }

  std::unique_ptr<Expression> Make(Expression::Kind kind, int position) {
    auto e = std::make_unique<Expression>();
    e->kind = kind;
    e->position = position;
    return e;
  }

  struct DepthGuard {
    explicit DepthGuard(Parser* p) : parser(p) {
      if (++parser->depth_ > kMaxExpressionDepth) parser->Fail("expression nested too deeply");
    }
    ~DepthGuard() { parser->depth_--; }
    Parser* parser;
  };

  std::unique_ptr<Expression> Sum() {
    DepthGuard guard(this);
    std::unique_ptr<Expression> left = Product();
    while (Peek('+') || Peek('-')) {
      const int position = pos_;
      const char op = text_[pos_++];
      auto e = Make(Expression::Kind::kBinary, position);
      e->op = op;
      e->args.push_back(std::move(left));
      e->args.push_back(Product());
      left = std::move(e);
    }
    return left;
  }

  std::unique_ptr<Expression> Product() {
    std::unique_ptr<Expression> left = Unary();
    while (Peek('*') || Peek('/')) {
      const int position = pos_;
      const char op = text_[pos_++];
      auto e = Make(Expression::Kind::kBinary, position);
      e->op = op;
      e->args.push_back(std::move(left));
      e->args.push_back(Unary());
      left = std::move(e);
    }
    return left;
  }

  std::unique_ptr<Expression> Unary() {
    DepthGuard guard(this);
    if (Peek('-')) {
      const int position = pos_++;
      auto e = Make(Expression::Kind::kNegate, position);
      e->args.push_back(Unary());
      return e;
    }
    return Postfix();
  }

  int Integer(const char* context) {
    Skip();
    const int start = pos_;
    while (pos_ < static_cast<int>(text_.size()) && std::isdigit(static_cast<unsigned char>(text_[pos_]))) pos_++;
    if (pos_ == start) Fail(std::string("expected a whole number ") + context);
    if (pos_ - start > 6) Fail("index too large");
    return std::atoi(text_.substr(start, pos_ - start).c_str());
  }

  std::unique_ptr<Expression> Postfix() {
    std::unique_ptr<Expression> e = Primary();
    for (;;) {
      if (Peek('.')) {
        const int position = pos_++;
        const std::string letters = Word();
        if (letters.empty()) Fail("expected components (x, y, z) after '.'");
        auto s = Make(Expression::Kind::kSwizzle, position);
        s->name = letters;
        s->args.push_back(std::move(e));
        e = std::move(s);
      } else if (Peek('[')) {
        const int position = pos_++;
        int begin = 0;
        bool has_begin = false;
        if (!Peek(':')) {
          begin = Integer("as an index");
          has_begin = true;
        }
        if (Accept(':')) {
          auto s = Make(Expression::Kind::kSlice, position);
          s->index = begin;
          s->end = Peek(']') ? -1 : Integer("as the end of a slice");
          Expect(']', "to close the slice");
          s->args.push_back(std::move(e));
          e = std::move(s);
        } else {
          if (!has_begin) Fail("expected an index");
          auto s = Make(Expression::Kind::kIndex, position);
          s->index = begin;
          Expect(']', "to close the index");
          s->args.push_back(std::move(e));
          e = std::move(s);
        }
      } else {
        return e;
      }
    }
  }

  std::string Word() {
    Skip();
    const int start = pos_;
    while (pos_ < static_cast<int>(text_.size()) &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      pos_++;
    }
    return text_.substr(start, pos_ - start);
  }

  std::unique_ptr<Expression> Primary() {
    Skip();
    const int position = pos_;
    if (pos_ >= static_cast<int>(text_.size())) Fail("expected a value, found the end");
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* start = text_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(start, &end);
      if (end == start) Fail("expected a number");
      pos_ += static_cast<int>(end - start);
      auto e = Make(Expression::Kind::kNumber, position);
      e->number = v;
      return e;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::string word = Word();
      static const char* const kTypes[] = {"body", "site", "geom", "joint", "actuator", "sensor"};
      for (const char* type : kTypes) {
        if (word == type && Peek(':')) {
          pos_++;
          const int name_position = pos_;
          const std::string name = Word();
          if (name.empty()) Fail(std::string("expected a ") + type + " name after '" + type + ":'");
          auto e = Make(Expression::Kind::kTypedName, name_position);
          e->type_name = word;
          e->name = name;
          return e;
        }
      }
      if (Accept('(')) {
        auto e = Make(Expression::Kind::kCall, position);
        e->name = word;
        if (!Accept(')')) {
          do {
            e->args.push_back(Sum());
          } while (Accept(','));
          Expect(')', "to close the arguments of " + word);
        }
        return e;
      }
      auto e = Make(Expression::Kind::kName, position);
      e->name = word;
      return e;
    }
    if (Accept('(')) {
      std::unique_ptr<Expression> e = Sum();
      Expect(')', "to close '('");
      return e;
    }
    if (Accept('[')) {
      auto e = Make(Expression::Kind::kList, position);
      do {
        e->args.push_back(Sum());
      } while (Accept(','));
      Expect(']', "to close the list");
      return e;
    }
    Fail(std::string("unexpected '") + c + "'");
  }

  void Expect(char c, const std::string& context) { Expect(c, context.c_str()); }

  const std::string& text_;
  int pos_ = 0;
  int depth_ = 0;
};

}  // namespace

std::unique_ptr<Expression> ParseExpression(const std::string& text, std::string* error, int* error_position) {
  if (text.size() > kMaxExpressionLength) {
    *error = "expression longer than " + std::to_string(kMaxExpressionLength) + " characters";
    *error_position = 0;
    return nullptr;
  }
  try {
    Parser parser(text);
    return parser.ParseAll();
  } catch (const SyntaxError& e) {
    *error = e.message;
    *error_position = e.position;
    return nullptr;
  }
}

}  // namespace compiler
}  // namespace hmpc
