//! The XML writer the renderers share ([`crate::description`], [`crate::ssv`]): quick-xml
//! with each element written from its name and attributes.

use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, Event};

/// An XML document being written.
pub(crate) struct Xml {
    /// The writer.
    pub(crate) w: Writer<Vec<u8>>,
}

impl Xml {
    fn tag<'a>(name: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
        let mut start = BytesStart::new(name);
        for &a in attributes {
            start.push_attribute(a);
        }
        start
    }

    /// `<name attributes>`.
    pub(crate) fn open(&mut self, name: &str, attributes: &[(&str, &str)]) -> std::io::Result<()> {
        self.w
            .write_event(Event::Start(Self::tag(name, attributes)))
    }

    /// `<name attributes/>`.
    pub(crate) fn empty(&mut self, name: &str, attributes: &[(&str, &str)]) -> std::io::Result<()> {
        self.w
            .write_event(Event::Empty(Self::tag(name, attributes)))
    }

    /// `</name>`.
    pub(crate) fn close(&mut self, name: &str) -> std::io::Result<()> {
        self.w.write_event(Event::End(BytesEnd::new(name)))
    }
}
