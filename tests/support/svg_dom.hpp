#pragma once
// A small DOM of an XML document read by expat, for the tests that read back the SVG the library writes:
// elements with their attributes and text, and finders by name, class and data-label.

#include <expat.h>
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace allan::test {


struct Node {
    std::string name;
    std::map<std::string, std::string> attributes;
    std::string text;  // character data of the element and of its descendants, in order
    std::vector<std::unique_ptr<Node>> children;

    std::string attr(const std::string& key) const {
        const auto it = attributes.find(key);
        return it == attributes.end() ? std::string() : it->second;
    }
    bool has(const std::string& key) const { return attributes.count(key) != 0; }
    double number(const std::string& key) const { return std::stod(attr(key)); }
};

struct Parsed {
    std::unique_ptr<Node> root;
    std::string error;
};

struct ParseState {
    std::unique_ptr<Node> root;
    std::vector<Node*> open;
};

inline void on_start(void* data, const XML_Char* name, const XML_Char** attributes) {
    auto* state = static_cast<ParseState*>(data);
    auto node = std::make_unique<Node>();
    node->name = name;
    for (int i = 0; attributes[i]; i += 2) node->attributes[attributes[i]] = attributes[i + 1];
    Node* raw = node.get();
    if (state->open.empty()) state->root = std::move(node);
    else state->open.back()->children.push_back(std::move(node));
    state->open.push_back(raw);
}

inline void on_end(void* data, const XML_Char*) { static_cast<ParseState*>(data)->open.pop_back(); }

inline void on_text(void* data, const XML_Char* s, int length) {
    for (Node* n : static_cast<ParseState*>(data)->open) n->text.append(s, static_cast<std::size_t>(length));
}

inline Parsed parse_xml(const std::string& text) {
    ParseState state;
    XML_Parser parser = XML_ParserCreate("UTF-8");
    XML_SetUserData(parser, &state);
    XML_SetElementHandler(parser, on_start, on_end);
    XML_SetCharacterDataHandler(parser, on_text);
    Parsed out;
    if (XML_Parse(parser, text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_ERROR)
        out.error = std::string(XML_ErrorString(XML_GetErrorCode(parser))) + " at line " +
                    std::to_string(XML_GetCurrentLineNumber(parser));
    XML_ParserFree(parser);
    out.root = std::move(state.root);
    return out;
}

inline void collect(const Node& n, const std::function<bool(const Node&)>& keep, std::vector<const Node*>& out) {
    if (keep(n)) out.push_back(&n);
    for (const auto& c : n.children) collect(*c, keep, out);
}

inline std::vector<const Node*> find_all(const Node& root, const std::function<bool(const Node&)>& keep) {
    std::vector<const Node*> out;
    collect(root, keep, out);
    return out;
}

inline std::vector<const Node*> elements(const Node& root, const std::string& name) {
    return find_all(root, [&](const Node& n) { return n.name == name; });
}

inline std::vector<const Node*> with_class(const Node& root, const std::string& css_class) {
    return find_all(root, [&](const Node& n) { return n.attr("class") == css_class; });
}

/// The group of class `css_class` whose data-label is `label`; fails the test when there is not one.
inline const Node& group(const Node& root, const std::string& css_class, const std::string& label) {
    const auto all = find_all(root, [&](const Node& n) { return n.name == "g" && n.attr("class") == css_class && n.attr("data-label") == label; });
    EXPECT_EQ(all.size(), 1u) << css_class << " '" << label << "'";
    static const Node none;
    return all.empty() ? none : *all.front();
}

inline std::vector<std::string> labels_of(const std::vector<const Node*>& nodes) {
    std::vector<std::string> out;
    for (const Node* n : nodes) out.push_back(n->attr("data-label"));
    return out;
}

inline std::vector<std::string> texts_of(const std::vector<const Node*>& nodes) {
    std::vector<std::string> out;
    for (const Node* n : nodes) out.push_back(n->text);
    return out;
}

}  // namespace allan::test
