// Ipopt's options read once (MemoOptionsList). Used by allocator_ipopt.cpp only.
#pragma once

#include <IpOptionsList.hpp>
#include <IpRegOptions.hpp>

#include <string>
#include <unordered_map>

namespace cddr::ipopt_detail {

using Ipopt::Index;
using Ipopt::Number;


/// Ipopt's OptionsList with every answer of its Get*Value methods kept.
/// Ipopt reads ~190 options at the start of every solve, ReOptimizeTNLP
/// included (each strategy object's InitializeImpl); each read costs ~2k
/// instructions (a lower-case copy of the name, a lookup in the registered
/// options and one in the user's options, string copies), ~0.4 M of the
/// ~0.7 M instructions of a solve that converges at its starting point.
/// Our options only change before the first solve, so a read is answered
/// from the memo after the first time; any Set*/clear/assignment drops the
/// memo. The base class stays the source of every answer (found flag, value
/// or default, exceptions for unknown or mistyped options, which are never
/// kept). The only difference: Ipopt's per-option "times used" counter
/// (printed by print_user_options) counts the first read only.
class MemoOptionsList final : public Ipopt::OptionsList {
 public:
  bool SetStringValue(const std::string& tag, const std::string& value, bool allow_clobber,
                      bool dont_print) override {
    forget();
    return OptionsList::SetStringValue(tag, value, allow_clobber, dont_print);
  }
  bool SetNumericValue(const std::string& tag, Number value, bool allow_clobber,
                       bool dont_print) override {
    forget();
    return OptionsList::SetNumericValue(tag, value, allow_clobber, dont_print);
  }
  bool SetIntegerValue(const std::string& tag, Index value, bool allow_clobber,
                       bool dont_print) override {
    forget();
    return OptionsList::SetIntegerValue(tag, value, allow_clobber, dont_print);
  }
  void clear() override {
    forget();
    OptionsList::clear();
  }
  void operator=(const OptionsList& source) override {
    forget();
    OptionsList::operator=(source);
  }
  void SetRegisteredOptions(const Ipopt::SmartPtr<Ipopt::RegisteredOptions> reg_options) override {
    forget();
    OptionsList::SetRegisteredOptions(reg_options);
  }

  bool GetStringValue(const std::string& tag, std::string& value,
                      const std::string& prefix) const override {
    return answer(slotFor(tag, prefix).text, value,
                  [&](std::string& v) { return OptionsList::GetStringValue(tag, v, prefix); });
  }
  bool GetEnumValue(const std::string& tag, Index& value, const std::string& prefix) const override {
    return answer(slotFor(tag, prefix).enumeration, value,
                  [&](Index& v) { return OptionsList::GetEnumValue(tag, v, prefix); });
  }
  bool GetBoolValue(const std::string& tag, bool& value, const std::string& prefix) const override {
    // The base class parses the answer of GetStringValue (memoised too).
    return answer(slotFor(tag, prefix).boolean, value,
                  [&](bool& v) { return OptionsList::GetBoolValue(tag, v, prefix); });
  }
  bool GetNumericValue(const std::string& tag, Number& value,
                       const std::string& prefix) const override {
    return answer(slotFor(tag, prefix).number, value,
                  [&](Number& v) { return OptionsList::GetNumericValue(tag, v, prefix); });
  }
  bool GetIntegerValue(const std::string& tag, Index& value,
                       const std::string& prefix) const override {
    return answer(slotFor(tag, prefix).integer, value,
                  [&](Index& v) { return OptionsList::GetIntegerValue(tag, v, prefix); });
  }

 private:
  /// One kept answer: the base class's return value (found) and value.
  template <class T>
  struct Memo {
    bool known = false;
    bool found = false;
    T value{};
  };
  /// Everything kept for one (prefix, tag), per Get* kind: Ipopt may read
  /// an option both as a string and as a bool.
  struct Slot {
    Memo<std::string> text;
    Memo<Index> enumeration, integer;
    Memo<Number> number;
    Memo<bool> boolean;
  };

  /// The kept answer, or the base class's (read) kept first. If read
  /// throws, nothing is kept and the next call asks the base class again.
  template <class T, class Read>
  static bool answer(Memo<T>& memo, T& value, Read&& read) {
    if (!memo.known) {
      memo.found = read(memo.value);
      memo.known = true;
    }
    value = memo.value;
    return memo.found;
  }

  /// Nearly every read has an empty prefix (the restoration phase reads
  /// with "resto."): those are found by the tag alone, without building a
  /// key. References stay valid while slots are added (unordered_map nodes
  /// do not move; the base GetBoolValue adds or reads a slot while
  /// answer() holds one); only forget() invalidates them.
  Slot& slotFor(const std::string& tag, const std::string& prefix) const {
    if (prefix.empty()) return m_plain[tag];
    return m_prefixed[prefix + '\n' + tag];
  }
  void forget() {
    m_plain.clear();
    m_prefixed.clear();
  }

  mutable std::unordered_map<std::string, Slot> m_plain;     // prefix ""
  mutable std::unordered_map<std::string, Slot> m_prefixed;  // prefix + '\n' + tag
};

}  // namespace cddr::ipopt_detail
