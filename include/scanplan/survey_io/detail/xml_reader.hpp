// A small XML pull reader for the OpenStreetMap XML subset (elements with
// attributes, comments, declarations, CDATA and text skipped); errors name the line.
#pragma once

#include "../../core/error.hpp"
#include "../../io/detail/text_source.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan::io::detail {

/// One start tag (with its attributes), or the end of an element.
struct xml_event {
    enum kind_t { start, end, done } kind = done;
    std::string name;
    std::vector<std::pair<std::string, std::string>> attributes; ///< values with entities decoded
    bool self_closing = false; ///< <tag/>: an `end` event follows at once
    std::size_t line = 0;

    /// The attribute's value, or nullptr when the tag does not have it.
    const std::string* attribute(std::string_view key) const {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
};

/// Reads `text` event by event. Throws parse_error("<prefix>.xml") for text
/// that is not well-formed: a tag left open, mismatched end tags, bad quoting,
/// unknown entities, a second root element.
class xml_reader {
public:
    xml_reader(std::string_view text, std::string file, std::string id_prefix = "footprints")
        : text_(text), file_(std::move(file)), id_(std::move(id_prefix).append(".xml")) {}

    xml_event next() {
        if (pending_end_) {
            pending_end_ = false;
            xml_event e;
            e.kind = xml_event::end;
            e.name = std::move(open_.back());
            e.line = line_;
            open_.pop_back();
            return e;
        }
        for (;;) {
            // Text between tags is ignored (OSM keeps everything in attributes).
            while (pos_ < text_.size() && text_[pos_] != '<') advance();
            if (pos_ >= text_.size()) {
                if (!open_.empty())
                    fail(std::string("the file ends inside element <").append(open_.back()).append("> (truncated?)"));
                if (!seen_root_) fail("no XML element found");
                return {};
            }
            const std::size_t tag_line = line_;
            if (starts_with("<!--")) {
                skip_past("-->", "an unterminated comment");
                continue;
            }
            if (starts_with("<![CDATA[")) {
                skip_past("]]>", "an unterminated CDATA section");
                continue;
            }
            if (starts_with("<?")) {
                skip_past("?>", "an unterminated processing instruction");
                continue;
            }
            if (starts_with("<!")) { // DOCTYPE and friends (no internal subset with '>' in it expected)
                skip_past(">", "an unterminated declaration");
                continue;
            }
            advance(); // '<'
            if (pos_ < text_.size() && text_[pos_] == '/') {
                advance();
                std::string name = read_name("an end tag");
                skip_space();
                expect('>', "the end tag </" + name);
                if (open_.empty()) fail(std::string("end tag </").append(name).append("> without a start tag"), tag_line);
                if (open_.back() != name)
                    fail(std::string("end tag </").append(name).append("> does not match <").append(open_.back()).append(">"),
                         tag_line);
                open_.pop_back();
                xml_event e;
                e.kind = xml_event::end;
                e.name = std::move(name);
                e.line = tag_line;
                return e;
            }
            xml_event e;
            e.kind = xml_event::start;
            e.line = tag_line;
            e.name = read_name("a start tag");
            if (open_.empty()) {
                if (seen_root_) fail(std::string("a second root element <").append(e.name).append(">"), tag_line);
                seen_root_ = true;
            }
            for (;;) {
                const bool spaced = skip_space();
                if (pos_ >= text_.size()) fail(std::string("the file ends inside the tag <").append(e.name), tag_line);
                const char c = text_[pos_];
                if (c == '>') {
                    advance();
                    break;
                }
                if (c == '/') {
                    advance();
                    expect('>', "the tag <" + e.name);
                    e.self_closing = true;
                    break;
                }
                if (!spaced) fail(std::string("expected a space before the attribute in <").append(e.name).append(">"));
                std::string key = read_name("an attribute name");
                skip_space();
                expect('=', "attribute " + key);
                skip_space();
                e.attributes.emplace_back(std::move(key), read_value());
            }
            open_.push_back(e.name);
            pending_end_ = e.self_closing;
            return e;
        }
    }

    std::size_t line() const { return line_; }
    const std::string& file() const { return file_; }

    [[noreturn]] void fail(const std::string& why, std::size_t line = 0) const {
        throw parse_error(id_, file_, line ? line : line_, std::string("malformed XML: ").append(why));
    }

private:
    bool starts_with(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }
    void advance() {
        if (text_[pos_] == '\n') ++line_;
        ++pos_;
    }
    void skip_past(std::string_view end, const char* what) {
        const std::size_t start_line = line_;
        const std::size_t at = text_.find(end, pos_);
        if (at == std::string_view::npos) fail(std::string("the file ends in ").append(what), start_line);
        while (pos_ < at + end.size()) advance();
    }
    bool skip_space() {
        bool any = false;
        while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r'))
            advance(), any = true;
        return any;
    }
    void expect(char c, const std::string& where) {
        if (pos_ >= text_.size() || text_[pos_] != c)
            fail(std::string("expected '").append(1, c).append("' in ").append(where).append(
                pos_ < text_.size() ? std::string(", got ").append(quoted_for_message(text_.substr(pos_, 1)))
                                    : std::string(" before the end of the file")));
        advance();
    }
    static bool name_char(char c) {
        const auto u = static_cast<unsigned char>(c);
        return u >= 0x80 || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
               c == ':' || c == '-' || c == '.';
    }
    std::string read_name(const char* what) {
        const std::size_t start = pos_;
        while (pos_ < text_.size() && name_char(text_[pos_])) ++pos_;
        if (pos_ == start)
            fail(std::string("expected a name in ").append(what).append(
                pos_ < text_.size() ? std::string(", got ").append(quoted_for_message(text_.substr(pos_, 1)))
                                    : std::string(" before the end of the file")));
        return std::string(text_.substr(start, pos_ - start));
    }
    std::string read_value() {
        if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\'')) fail("an attribute value must be quoted");
        const char quote = text_[pos_];
        const std::size_t start_line = line_;
        advance();
        std::string out;
        for (;;) {
            if (pos_ >= text_.size()) fail("the file ends inside an attribute value", start_line);
            const char c = text_[pos_];
            if (c == quote) {
                advance();
                return out;
            }
            if (c == '<') fail("'<' inside an attribute value");
            if (c == '&') {
                const std::size_t semi = text_.find(';', pos_);
                if (semi == std::string_view::npos || semi - pos_ > 12) fail("an '&' that starts no entity in an attribute value");
                decode_entity(text_.substr(pos_ + 1, semi - pos_ - 1), out);
                while (pos_ <= semi) advance();
                continue;
            }
            out += c;
            advance();
        }
    }
    void decode_entity(std::string_view e, std::string& out) const {
        if (e == "amp") out += '&';
        else if (e == "lt") out += '<';
        else if (e == "gt") out += '>';
        else if (e == "quot") out += '"';
        else if (e == "apos") out += '\'';
        else if (e.size() >= 2 && e[0] == '#') {
            std::uint32_t cp = 0;
            const bool hex = e[1] == 'x' || e[1] == 'X';
            const std::string_view digits = e.substr(hex ? 2 : 1);
            if (digits.empty()) fail(std::string("bad character reference &").append(e).append(";"));
            for (char c : digits) {
                unsigned d = 0;
                if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
                else if (hex && c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
                else if (hex && c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
                else fail(std::string("bad character reference &").append(e).append(";"));
                cp = cp * (hex ? 16 : 10) + d;
                if (cp > 0x10FFFF) fail(std::string("character reference &").append(e).append("; is beyond Unicode"));
            }
            append_utf8(cp, out);
        } else {
            fail(std::string("unknown entity &").append(e).append(";"));
        }
    }
    static void append_utf8(std::uint32_t cp, std::string& out) {
        if (cp < 0x80) {
            out += static_cast<char>(cp);
        } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (cp >> 18));
            out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    std::string_view text_;
    std::string file_;
    std::string id_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
    std::vector<std::string> open_;
    bool pending_end_ = false;
    bool seen_root_ = false;
};

} // namespace scanplan::io::detail
