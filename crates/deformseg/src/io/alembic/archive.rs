//! Alembic's layer over Ogawa: objects, their properties, and the samples of each property.
//!
//! The root group holds the archive's version, its library version, the top object, the
//! archive's metadata, the time samplings and the metadata that headers refer to by index.
//! An object's group holds its properties (a compound), its child objects, and last the
//! headers of those children (name and metadata each, then 32 bytes of digests). A compound
//! property's group holds its properties and last their headers. A scalar property holds a
//! byte string per stored sample, an array property two (the values, and their dimensions);
//! every sample's values begin with a 16-byte digest.
//!
//! A property header packs its kind, value type, extent, metadata index and the size of its
//! integers into one u32 (`info`), then the sample counts, time sampling, name and inline
//! metadata, as integers of that size. Alembic documents none of this layer; it is read here
//! as the Alembic library (1.8) writes it.

use crate::error::Result;
use crate::io::alembic::ogawa::{Child, Container};
use crate::io::byte_source::ByteSource;

/// Bytes of the digest before each sample's values.
const SAMPLE_DIGEST_BYTES: u64 = 16;

/// Bytes of the two digests after an object's child headers.
const OBJECT_DIGEST_BYTES: usize = 32;

/// A metadata index that says the metadata follows inline.
const INLINE_METADATA: u8 = 0xff;

/// When a property's samples are taken: every `per_cycle` seconds, the times of one cycle
/// repeating (uniform sampling has one time a cycle).
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSampling {
    /// Seconds a cycle lasts.
    pub per_cycle: f64,
    /// The sample times of the first cycle, in seconds.
    pub times: Vec<f64>,
}

impl TimeSampling {
    /// Samples per second, for uniform sampling.
    pub fn rate(&self) -> Option<f64> {
        (self.times.len() == 1).then(|| self.frame_rate())?
    }

    /// Frames per second, one frame a cycle, for cyclic sampling of at least one time a
    /// cycle (acyclic sampling stores DBL_MAX / 32 as its cycle).
    pub fn frame_rate(&self) -> Option<f64> {
        let cyclic = self.per_cycle > 0.0 && self.per_cycle < 1e6;
        (cyclic && !self.times.is_empty()).then(|| 1.0 / self.per_cycle)
    }

    /// Where each of a cycle's times falls, in frames from the nearest frame (−0.5 to 0.5;
    /// 0 on the frame).
    pub fn offsets_in_frame(&self) -> impl Iterator<Item = f64> + '_ {
        self.times.iter().map(|time| {
            let cycles = time / self.per_cycle;
            cycles - cycles.round()
        })
    }

    /// For cyclic sampling of several times a cycle (an exporter's sub-frames, for motion
    /// blur: Blender's Transform and Geometry Samples): which of a cycle's samples falls on
    /// the frame, the one nearest a whole multiple of the cycle. `None` for one sample a
    /// cycle, or acyclic sampling.
    pub fn frame_phase(&self) -> Option<usize> {
        if self.times.len() < 2 {
            return None;
        }
        self.frame_rate()?;
        let offsets: Vec<f64> = self.offsets_in_frame().map(f64::abs).collect();
        (0..offsets.len()).min_by(|&a, &b| offsets[a].total_cmp(&offsets[b]))
    }
}

/// What a property is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A group of properties.
    Compound,
    /// One value (of `extent` numbers) a sample.
    Scalar,
    /// An array of values a sample.
    Array,
}

/// A property's header.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyHeader {
    /// Its name, unique in its compound.
    pub name: String,
    /// Compound, scalar or array.
    pub kind: Kind,
    /// The type of its numbers: 0 bool, 1 u8, … 6 i32, … 10 f32, 11 f64, 12 string.
    pub pod: u8,
    /// Numbers a value (3 for a point).
    pub extent: u8,
    /// Samples in time (the first is sample 0).
    pub samples: u32,
    /// The first and last sample that differ from their predecessor; samples before the
    /// first are sample 0, samples after the last are the last. (0, 0): constant.
    pub changed: (u32, u32),
    /// Index of its time sampling in [`Archive::time_samplings`].
    pub time_sampling: u32,
}

impl PropertyHeader {
    /// How many samples are stored.
    pub fn stored(&self) -> u64 {
        match self.changed {
            (0, 0) => 1,
            // One sample written with no flags reads as (1, 0).
            (first, last) => (i64::from(last) - i64::from(first) + 2).max(1) as u64,
        }
    }

    /// The stored sample that holds sample `index`.
    pub fn stored_index(&self, index: u32) -> u64 {
        let (first, last) = self.changed;
        if self.stored() == 1 || index < first {
            0
        } else if index >= last {
            // More than one stored sample: first ≤ last, both at least 1.
            u64::from(last - first) + 1
        } else {
            u64::from(index - first) + 1
        }
    }

    /// Whether it holds more than one distinct sample.
    pub fn is_animated(&self) -> bool {
        self.stored() > 1
    }

    /// Bytes a number takes, for the numeric types.
    pub fn pod_bytes(&self) -> Option<u64> {
        Some(match self.pod {
            0..=2 => 1,
            3 | 4 | 9 => 2,
            5 | 6 | 10 => 4,
            7 | 8 | 11 => 8,
            _ => return None,
        })
    }
}

/// An object: its path, its schema, where its properties are, and its children.
#[derive(Debug, Clone)]
pub struct Object {
    /// `/Sheet/Grid`: the names from the top object down.
    pub path: String,
    /// The `schema` of its metadata (`AbcGeom_PolyMesh_v1`), or empty.
    pub schema: String,
    /// Its top compound property.
    pub properties: Child,
    /// Its children: their paths and schemas, where they are.
    pub children: Vec<(String, String, Child)>,
}

/// A compound property: the headers of its properties and where each is.
#[derive(Debug, Clone)]
pub struct Compound {
    /// The properties' headers.
    pub headers: Vec<PropertyHeader>,
    children: Vec<Child>,
}

impl Compound {
    /// The property named `name`: its header and group.
    pub fn get(&self, name: &str) -> Option<(&PropertyHeader, Child)> {
        let index = self.headers.iter().position(|h| h.name == name)?;
        Some((&self.headers[index], self.children[index]))
    }
}

/// A scalar or array property whose stored samples have been listed.
#[derive(Debug, Clone)]
pub struct Property {
    /// Its header.
    pub header: PropertyHeader,
    /// Where it is, for errors: `/Sheet/Grid .geom/P`.
    pub location: String,
    /// The byte string of each stored sample's values.
    values: Vec<Child>,
}

/// An Alembic archive over Ogawa.
pub struct Archive<B> {
    /// The container.
    pub container: Container<B>,
    /// The time samplings properties refer to; 0 is one sample a second from time 0.
    pub time_samplings: Vec<TimeSampling>,
    /// For each time sampling, the most samples any property written on it holds, as the
    /// writer recorded it: the archive's length, which a mesh that holds still does not tell.
    pub most_samples: Vec<u32>,
    /// The metadata headers refer to by index; 0 is empty.
    metadata: Vec<String>,
}

impl<B: ByteSource> Archive<B> {
    /// Reads the root group's time samplings and indexed metadata.
    pub fn new(container: Container<B>) -> Result<Self> {
        let root = container.root().to_vec();
        if root.len() < 6 {
            return Err(container.error(
                "the root group",
                format!(
                    "has {} children; an Alembic archive has at least 6 (an Ogawa file of \
                     another kind?)",
                    root.len()
                ),
            ));
        }
        let (time_samplings, most_samples) =
            parse_time_samplings(&container.data(root[4], "the time samplings")?)
                .ok_or_else(|| container.error("the time samplings", "are truncated".into()))?;
        let metadata = parse_indexed_metadata(&container.data(root[5], "the indexed metadata")?)
            .ok_or_else(|| container.error("the indexed metadata", "is truncated".into()))?;
        Ok(Self {
            container,
            time_samplings,
            most_samples,
            metadata,
        })
    }

    /// The top object, whose children are the scene's objects.
    pub fn top(&self) -> Result<Object> {
        self.object(self.container.root()[2], String::new(), String::new())
    }

    /// The object at `child`, whose path is `path`.
    pub fn object(&self, child: Child, path: String, schema: String) -> Result<Object> {
        let location = if path.is_empty() { "/" } else { path.as_str() };
        let group = self.container.group(child, location)?;
        let [properties, objects @ .., headers] = group.as_slice() else {
            return Err(self
                .container
                .error(location, "has neither properties nor child headers".into()));
        };
        let mut bytes = self.container.data(*headers, location)?;
        bytes.truncate(bytes.len().saturating_sub(OBJECT_DIGEST_BYTES));
        let names = parse_object_headers(&bytes, &self.metadata).ok_or_else(|| {
            self.container
                .error(location, "its child objects' headers are corrupt".into())
        })?;
        if names.len() != objects.len() {
            return Err(self.container.error(
                location,
                format!(
                    "has {} child objects but {} headers",
                    objects.len(),
                    names.len()
                ),
            ));
        }
        let children = names
            .into_iter()
            .zip(objects)
            .map(|((name, metadata), &child)| {
                (format!("{path}/{name}"), schema_of(&metadata), child)
            })
            .collect();
        Ok(Object {
            path,
            schema,
            properties: *properties,
            children,
        })
    }

    /// The compound property at `child`; `location` names it in errors.
    pub fn compound(&self, child: Child, location: &str) -> Result<Compound> {
        let group = self.container.group(child, location)?;
        let Some((headers, children)) = group.split_last() else {
            return Ok(Compound {
                headers: Vec::new(),
                children: Vec::new(),
            });
        };
        let bytes = self.container.data(*headers, location)?;
        let headers = parse_property_headers(&bytes, &self.metadata)
            .filter(|headers| headers.len() == children.len())
            .ok_or_else(|| {
                self.container
                    .error(location, "its properties' headers are corrupt".into())
            })?;
        for header in &headers {
            if header.kind != Kind::Compound
                && header.time_sampling as usize >= self.time_samplings.len()
            {
                return Err(self.container.error(
                    &format!("{location}/{}", header.name),
                    format!(
                        "names time sampling {}, but the archive has {}",
                        header.time_sampling,
                        self.time_samplings.len()
                    ),
                ));
            }
        }
        Ok(Compound {
            headers,
            children: children.to_vec(),
        })
    }

    /// The property `header` at `child`, with its stored samples listed.
    pub fn property(
        &self,
        header: &PropertyHeader,
        child: Child,
        location: String,
    ) -> Result<Property> {
        let samples = self.container.group(child, &location)?;
        let per_sample = if header.kind == Kind::Array { 2 } else { 1 };
        if (samples.len() as u64) < header.stored() * per_sample {
            return Err(self.container.error(
                &location,
                format!(
                    "declares {} stored samples but holds {}",
                    header.stored(),
                    samples.len() as u64 / per_sample
                ),
            ));
        }
        let values = samples.into_iter().step_by(per_sample as usize).collect();
        Ok(Property {
            header: header.clone(),
            location,
            values,
        })
    }

    /// Where sample `index` of `property` has its values (after the digest): offset and
    /// length in bytes.
    pub fn sample_span(&self, property: &Property, index: u32) -> Result<(u64, u64)> {
        let stored = property.header.stored_index(index) as usize;
        self.stored_span(
            property,
            stored,
            &format!("{}, sample {index}", property.location),
        )
    }

    /// The values of `property`'s stored sample `stored` (below its header's
    /// [`stored`](PropertyHeader::stored) count), as bytes: what a property's distinct values
    /// are read by, each once.
    pub fn stored_sample(&self, property: &Property, stored: usize) -> Result<Vec<u8>> {
        let location = format!("{}, stored sample {stored}", property.location);
        let (offset, length) = self.stored_span(property, stored, &location)?;
        self.container.read(offset, length)
    }

    /// Where stored sample `stored` of `property` has its values (after the digest).
    fn stored_span(
        &self,
        property: &Property,
        stored: usize,
        location: &str,
    ) -> Result<(u64, u64)> {
        let (offset, length) = self
            .container
            .data_span(property.values[stored], location)?;
        if length == 0 {
            return Ok((0, 0));
        }
        if length < SAMPLE_DIGEST_BYTES {
            return Err(self.container.error(
                location,
                format!("holds {length} bytes, fewer than its 16-byte digest"),
            ));
        }
        Ok((offset + SAMPLE_DIGEST_BYTES, length - SAMPLE_DIGEST_BYTES))
    }

    /// The values of sample `index` of `property`, as bytes.
    pub fn sample(&self, property: &Property, index: u32) -> Result<Vec<u8>> {
        let (offset, length) = self.sample_span(property, index)?;
        self.container.read(offset, length)
    }

    /// The values of sample `index` of `property`, which should take `length` bytes: read
    /// with their count and digest in one go when they do, else as [`sample`](Self::sample)
    /// reads them (whose errors then apply), for the caller to refuse their length.
    pub fn sample_of_length(&self, property: &Property, index: u32, length: u64) -> Result<Values> {
        let stored = property.header.stored_index(index) as usize;
        let counted = length.saturating_add(SAMPLE_DIGEST_BYTES);
        if let Some(bytes) = self
            .container
            .counted_data(property.values[stored], counted)
        {
            let start = 8 + SAMPLE_DIGEST_BYTES as usize;
            return Ok(Values { bytes, start });
        }
        let bytes = self.sample(property, index)?;
        Ok(Values { bytes, start: 0 })
    }
}

/// A sample's values: the bytes after `start` of what was read.
pub struct Values {
    bytes: Vec<u8>,
    start: usize,
}

impl std::ops::Deref for Values {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        &self.bytes[self.start..]
    }
}

/// The `schema` entry of `metadata` (`key=value` pairs separated by `;`).
fn schema_of(metadata: &str) -> String {
    metadata
        .split(';')
        .find_map(|pair| pair.strip_prefix("schema="))
        .unwrap_or("")
        .to_owned()
}

/// A cursor over a header's bytes; `None` once they run out.
struct Cursor<'a> {
    bytes: &'a [u8],
}

impl<'a> Cursor<'a> {
    fn take(&mut self, count: usize) -> Option<&'a [u8]> {
        if count > self.bytes.len() {
            return None;
        }
        let (taken, rest) = self.bytes.split_at(count);
        self.bytes = rest;
        Some(taken)
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }

    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }

    /// An integer of 1, 2 or 4 bytes (size hint 0, 1, 2).
    fn sized(&mut self, hint: u32) -> Option<u32> {
        let bytes = self.take(1 << hint)?;
        Some(
            bytes
                .iter()
                .rev()
                .fold(0, |value, &b| (value << 8) | u32::from(b)),
        )
    }

    fn text(&mut self, length: u32) -> Option<String> {
        Some(String::from_utf8_lossy(self.take(length as usize)?).into_owned())
    }
}

/// The archive's time samplings and, for each, the largest sample count: the count (u32),
/// the cycle (f64), the times a cycle (u32) and those times (f64 each). Index 0 is implicit.
fn parse_time_samplings(bytes: &[u8]) -> Option<(Vec<TimeSampling>, Vec<u32>)> {
    let mut cursor = Cursor { bytes };
    let mut samplings = Vec::new();
    let mut most_samples = Vec::new();
    while !cursor.bytes.is_empty() {
        most_samples.push(cursor.u32()?);
        let per_cycle = cursor.f64()?;
        let count = cursor.u32()? as usize;
        if count > cursor.bytes.len() / 8 {
            return None;
        }
        let times = (0..count).map(|_| cursor.f64()).collect::<Option<_>>()?;
        samplings.push(TimeSampling { per_cycle, times });
    }
    if samplings.is_empty() {
        samplings.push(TimeSampling {
            per_cycle: 1.0,
            times: vec![0.0],
        });
        most_samples.push(1);
    }
    Some((samplings, most_samples))
}

/// The metadata that headers refer to by index: a length (u8) and the text, each; index 0
/// is the empty metadata, which is not stored.
fn parse_indexed_metadata(bytes: &[u8]) -> Option<Vec<String>> {
    let mut cursor = Cursor { bytes };
    let mut metadata = vec![String::new()];
    while !cursor.bytes.is_empty() {
        let length = cursor.sized(0)?;
        metadata.push(cursor.text(length)?);
    }
    Some(metadata)
}

/// Metadata by `index`, or inline after it (u32 length in object headers, sized in
/// property headers).
fn metadata_at(
    index: u32,
    metadata: &[String],
    cursor: &mut Cursor<'_>,
    inline_length: impl FnOnce(&mut Cursor<'_>) -> Option<u32>,
) -> Option<String> {
    if index == u32::from(INLINE_METADATA) {
        let length = inline_length(cursor)?;
        return cursor.text(length);
    }
    metadata.get(index as usize).cloned()
}

/// Child objects' headers: name (u32 length and text) and metadata, each.
fn parse_object_headers(bytes: &[u8], metadata: &[String]) -> Option<Vec<(String, String)>> {
    let mut cursor = Cursor { bytes };
    let mut headers = Vec::new();
    while !cursor.bytes.is_empty() {
        let length = cursor.u32()?;
        let name = cursor.text(length)?;
        let index = u32::from(cursor.take(1)?[0]);
        let text = metadata_at(index, metadata, &mut cursor, |c| c.u32())?;
        headers.push((name, text));
    }
    Some(headers)
}

/// A compound's property headers.
fn parse_property_headers(bytes: &[u8], metadata: &[String]) -> Option<Vec<PropertyHeader>> {
    let mut cursor = Cursor { bytes };
    let mut headers = Vec::new();
    while !cursor.bytes.is_empty() {
        headers.push(parse_property_header(&mut cursor, metadata)?);
    }
    Some(headers)
}

/// One property header: `info`'s bits 0–1 the kind, 2–3 the integer size, 4–7 the value
/// type, 8 a time sampling follows, 9 the first and last changed samples follow, 11 the
/// property is constant, 12–19 the extent, 20–27 the metadata index.
fn parse_property_header(cursor: &mut Cursor<'_>, metadata: &[String]) -> Option<PropertyHeader> {
    let info = cursor.u32()?;
    let hint = (info >> 2) & 3;
    if hint == 3 {
        return None;
    }
    let kind = match info & 3 {
        0 => Kind::Compound,
        1 => Kind::Scalar,
        _ => Kind::Array,
    };
    let (mut samples, mut changed, mut time_sampling) = (0, (0, 0), 0);
    if kind != Kind::Compound {
        samples = cursor.sized(hint)?;
        changed = if info & 0x200 != 0 {
            (cursor.sized(hint)?, cursor.sized(hint)?)
        } else if info & 0x800 != 0 {
            (0, 0)
        } else {
            (1, samples.saturating_sub(1))
        };
        if info & 0x100 != 0 {
            time_sampling = cursor.sized(hint)?;
        }
        // A header whose changed samples run backwards or past its count is corrupt.
        let (first, last) = changed;
        if (first, last) != (0, 0)
            && (first == 0 || first > last.saturating_add(1) || last >= samples.max(1))
        {
            return None;
        }
    }
    let length = cursor.sized(hint)?;
    let name = cursor.text(length)?;
    metadata_at((info >> 20) & 0xff, metadata, cursor, |c| c.sized(hint))?;
    Some(PropertyHeader {
        name,
        kind,
        pod: ((info >> 4) & 0xf) as u8,
        extent: ((info >> 12) & 0xff) as u8,
        samples,
        changed,
        time_sampling,
    })
}

#[cfg(test)]
mod tests {
    use super::TimeSampling;

    fn sampling(per_cycle: f64, times: &[f64]) -> TimeSampling {
        TimeSampling {
            per_cycle,
            times: times.to_vec(),
        }
    }

    #[test]
    fn the_sub_frame_on_the_frame_is_the_one_read() {
        let frame = 1.0 / 24.0;
        // Blender's shutter 0 to 0.5 in two samples: frame 1 at 1/24 s, then a quarter on.
        let after = sampling(frame, &[frame, 1.25 * frame]);
        assert_eq!(after.frame_phase(), Some(0));
        assert_eq!(after.frame_rate(), Some(24.0));
        assert_eq!(after.rate(), None);
        // A shutter that opens before the frame: its second sample is the frame's.
        let before = sampling(frame, &[0.75 * frame, frame]);
        assert_eq!(before.frame_phase(), Some(1));
    }

    #[test]
    fn one_time_a_cycle_and_acyclic_sampling_have_no_sub_frames() {
        let uniform = sampling(1.0 / 30.0, &[1.0 / 30.0]);
        assert_eq!(uniform.frame_phase(), None);
        assert_eq!(uniform.rate(), Some(30.0));
        let acyclic = sampling(f64::MAX / 32.0, &[0.0, 0.1, 0.35]);
        assert_eq!(acyclic.frame_phase(), None);
        assert_eq!(acyclic.rate(), None);
        assert_eq!(acyclic.frame_rate(), None);
    }
}
