//! A minimal protobuf writer: the wire format for the few field types `trace.mcap` uses (double,
//! varint integers, strings, nested messages) and the schema descriptors Foxglove needs.
//!
//! An MCAP schema with encoding `protobuf` holds a serialized `google.protobuf.FileDescriptorSet`
//! naming every `.proto` file the message type needs (its own and its imports). The descriptors
//! are built here from plain tables ([`MessageType`]), so no `protoc` and no generated code are
//! involved. Field numbers and names of the Foxglove and Google types follow their published
//! `.proto` files (`foxglove/FrameTransform.proto`, `google/protobuf/timestamp.proto`).
//!
//! Wire format (protobuf encoding guide): every field is a key `(number << 3) | wire_type` as a
//! varint, then the value: wire type 0 varint, 1 eight little-endian bytes (double), 2 a varint
//! length and that many bytes (string, nested message). Messages here are small (under 128 bytes
//! for nested ones), so a nested message is written to a scratch buffer and copied after its
//! length.

/// Wire type of varint fields (int32, int64, uint32, enum).
const VARINT: u64 = 0;
/// Wire type of 64-bit fields (double).
const FIXED64: u64 = 1;
/// Wire type of length-delimited fields (string, bytes, message).
const LEN: u64 = 2;

/// Append `v` as a base-128 varint.
pub fn put_varint(out: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
}

fn put_key(out: &mut Vec<u8>, field: u32, wire_type: u64) {
    put_varint(out, (u64::from(field) << 3) | wire_type);
}

/// Append a `double` field (written even when 0, so every message of a topic has one size).
pub fn put_double(out: &mut Vec<u8>, field: u32, v: f64) {
    put_key(out, field, FIXED64);
    out.extend_from_slice(&v.to_le_bytes());
}

/// Append an unsigned integer field (`uint32`, `uint64`, a non-negative `int32`/`int64`, enum).
pub fn put_uint(out: &mut Vec<u8>, field: u32, v: u64) {
    put_key(out, field, VARINT);
    put_varint(out, v);
}

/// Append a length-delimited field (`string`, `bytes`, or an encoded message).
pub fn put_bytes(out: &mut Vec<u8>, field: u32, bytes: &[u8]) {
    put_key(out, field, LEN);
    put_varint(out, bytes.len() as u64);
    out.extend_from_slice(bytes);
}

/// Append a nested message field whose body `body` writes; `scratch` is reused between calls.
pub fn put_message(
    out: &mut Vec<u8>,
    scratch: &mut Vec<u8>,
    field: u32,
    body: impl FnOnce(&mut Vec<u8>),
) {
    scratch.clear();
    body(scratch);
    put_bytes(out, field, scratch);
}

/// Append a `google.protobuf.Timestamp` field: `seconds` (1) and `nanos` (2).
pub fn put_timestamp(out: &mut Vec<u8>, scratch: &mut Vec<u8>, field: u32, sec: u64, nsec: u32) {
    put_message(out, scratch, field, |m| {
        put_uint(m, 1, sec);
        put_uint(m, 2, u64::from(nsec));
    });
}

/// The type of a message field, as `FieldDescriptorProto.Type` numbers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldType {
    /// `double` (TYPE_DOUBLE = 1).
    Double,
    /// `int64` (TYPE_INT64 = 3).
    Int64,
    /// `int32` (TYPE_INT32 = 5).
    Int32,
    /// `string` (TYPE_STRING = 9).
    String,
    /// A message type, by its fully qualified name with a leading dot (TYPE_MESSAGE = 11).
    Message(&'static str),
}

impl FieldType {
    fn number(self) -> u64 {
        match self {
            FieldType::Double => 1,
            FieldType::Int64 => 3,
            FieldType::Int32 => 5,
            FieldType::String => 9,
            FieldType::Message(_) => 11,
        }
    }
}

/// One field of a message type: name, number, type (singular, proto3).
#[derive(Debug, Clone)]
pub struct Field {
    /// Field name (a protobuf identifier).
    pub name: std::borrow::Cow<'static, str>,
    pub number: u32,
    pub ty: FieldType,
}

/// A message type and the `.proto` file that declares it.
#[derive(Debug, Clone)]
pub struct MessageType {
    /// File name, e.g. `foxglove/Vector3.proto`.
    pub file: &'static str,
    /// Package, e.g. `foxglove`.
    pub package: &'static str,
    /// Unqualified message name, e.g. `Vector3`.
    pub name: &'static str,
    /// Files this one imports (every message type a field refers to).
    pub imports: Vec<&'static str>,
    pub fields: Vec<Field>,
}

impl MessageType {
    /// The fully qualified name, e.g. `foxglove.Vector3` (the MCAP schema name).
    pub fn full_name(&self) -> String {
        format!("{}.{}", self.package, self.name)
    }

    /// This type's `FileDescriptorProto`, encoded.
    fn file_descriptor(&self) -> Vec<u8> {
        let mut scratch = Vec::new();
        let mut message = Vec::new();
        put_bytes(&mut message, 1, self.name.as_bytes());
        for f in &self.fields {
            // FieldDescriptorProto: name 1, number 3, label 4 (1 = optional), type 5,
            // type_name 6, json_name 10.
            put_message(&mut message, &mut scratch, 2, |d| {
                put_bytes(d, 1, f.name.as_bytes());
                put_uint(d, 3, u64::from(f.number));
                put_uint(d, 4, 1);
                put_uint(d, 5, f.ty.number());
                if let FieldType::Message(type_name) = f.ty {
                    put_bytes(d, 6, type_name.as_bytes());
                }
                put_bytes(d, 10, f.name.as_bytes());
            });
        }
        // FileDescriptorProto: name 1, package 2, dependency 3, message_type 4, syntax 12.
        let mut file = Vec::new();
        put_bytes(&mut file, 1, self.file.as_bytes());
        put_bytes(&mut file, 2, self.package.as_bytes());
        for import in &self.imports {
            put_bytes(&mut file, 3, import.as_bytes());
        }
        put_bytes(&mut file, 4, &message);
        put_bytes(&mut file, 12, b"proto3");
        file
    }
}

/// A serialized `google.protobuf.FileDescriptorSet` (field 1: repeated `FileDescriptorProto`)
/// holding `types` in order; list imported files before the files that import them.
pub fn file_descriptor_set(types: &[&MessageType]) -> Vec<u8> {
    let mut set = Vec::new();
    for t in types {
        put_bytes(&mut set, 1, &t.file_descriptor());
    }
    set
}

/// `google.protobuf.Timestamp` (google/protobuf/timestamp.proto).
pub fn timestamp_type() -> MessageType {
    MessageType {
        file: "google/protobuf/timestamp.proto",
        package: "google.protobuf",
        name: "Timestamp",
        imports: Vec::new(),
        fields: vec![
            Field {
                name: "seconds".into(),
                number: 1,
                ty: FieldType::Int64,
            },
            Field {
                name: "nanos".into(),
                number: 2,
                ty: FieldType::Int32,
            },
        ],
    }
}

/// A Foxglove message type whose fields are all doubles named `names` (numbered from 1).
fn foxglove_doubles(name: &'static str, file: &'static str, names: &[&'static str]) -> MessageType {
    MessageType {
        file,
        package: "foxglove",
        name,
        imports: Vec::new(),
        fields: names
            .iter()
            .zip(1..)
            .map(|(&name, number)| Field {
                name: name.into(),
                number,
                ty: FieldType::Double,
            })
            .collect(),
    }
}

/// The schema of `foxglove.FrameTransform`: the descriptor set with its imports
/// (`google.protobuf.Timestamp`, `foxglove.Vector3`, `foxglove.Quaternion`).
pub fn frame_transform_schema() -> Vec<u8> {
    let vector3 = foxglove_doubles("Vector3", "foxglove/Vector3.proto", &["x", "y", "z"]);
    let quaternion = foxglove_doubles(
        "Quaternion",
        "foxglove/Quaternion.proto",
        &["x", "y", "z", "w"],
    );
    let frame_transform = MessageType {
        file: "foxglove/FrameTransform.proto",
        package: "foxglove",
        name: "FrameTransform",
        imports: vec![
            "foxglove/Quaternion.proto",
            "foxglove/Vector3.proto",
            "google/protobuf/timestamp.proto",
        ],
        fields: vec![
            Field {
                name: "timestamp".into(),
                number: 1,
                ty: FieldType::Message(".google.protobuf.Timestamp"),
            },
            Field {
                name: "parent_frame_id".into(),
                number: 2,
                ty: FieldType::String,
            },
            Field {
                name: "child_frame_id".into(),
                number: 3,
                ty: FieldType::String,
            },
            Field {
                name: "translation".into(),
                number: 4,
                ty: FieldType::Message(".foxglove.Vector3"),
            },
            Field {
                name: "rotation".into(),
                number: 5,
                ty: FieldType::Message(".foxglove.Quaternion"),
            },
        ],
    };
    file_descriptor_set(&[&timestamp_type(), &vector3, &quaternion, &frame_transform])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// One decoded field: number and value (varint, fixed64 bits or bytes).
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) enum Value {
        Varint(u64),
        Fixed64(u64),
        Bytes(Vec<u8>),
    }

    fn varint(bytes: &[u8], at: &mut usize) -> u64 {
        let mut v = 0u64;
        for shift in (0..64).step_by(7) {
            let b = bytes[*at];
            *at += 1;
            v |= u64::from(b & 0x7f) << shift;
            if b < 0x80 {
                break;
            }
        }
        v
    }

    /// Splits an encoded message into its fields, in order (panics on malformed input: tests
    /// only).
    pub(crate) fn decode(bytes: &[u8]) -> Vec<(u32, Value)> {
        let mut at = 0;
        let mut fields = Vec::new();
        while at < bytes.len() {
            let key = varint(bytes, &mut at);
            let value = match key & 7 {
                0 => Value::Varint(varint(bytes, &mut at)),
                1 => {
                    let mut b = [0u8; 8];
                    b.copy_from_slice(&bytes[at..at + 8]);
                    at += 8;
                    Value::Fixed64(u64::from_le_bytes(b))
                }
                2 => {
                    let n = varint(bytes, &mut at) as usize;
                    at += n;
                    Value::Bytes(bytes[at - n..at].to_vec())
                }
                w => panic!("unexpected wire type {w}"),
            };
            fields.push(((key >> 3) as u32, value));
        }
        fields
    }

    #[test]
    fn varints_follow_the_encoding_guide() {
        let mut out = Vec::new();
        put_varint(&mut out, 1);
        put_varint(&mut out, 150);
        put_varint(&mut out, 300);
        assert_eq!(out, [0x01, 0x96, 0x01, 0xac, 0x02]);
        let mut out = Vec::new();
        put_varint(&mut out, u64::MAX);
        assert_eq!(out.len(), 10);
        assert_eq!(varint(&out, &mut 0), u64::MAX);
    }

    #[test]
    fn fields_have_the_documented_keys() {
        let mut out = Vec::new();
        put_double(&mut out, 2, 1.5);
        assert_eq!(out[0], (2 << 3) | 1);
        assert_eq!(&out[1..], &1.5f64.to_le_bytes());
        let mut out = Vec::new();
        put_bytes(&mut out, 3, b"boat");
        assert_eq!(out, [(3 << 3) | 2, 4, b'b', b'o', b'a', b't']);
        let mut out = Vec::new();
        put_timestamp(&mut out, &mut Vec::new(), 1, 8, 500_000_000);
        let fields = decode(&out);
        assert_eq!(fields.len(), 1);
        let Value::Bytes(inner) = &fields[0].1 else {
            panic!("timestamp is a nested message")
        };
        assert_eq!(
            decode(inner),
            [(1, Value::Varint(8)), (2, Value::Varint(500_000_000))]
        );
    }

    fn text(v: &Value) -> String {
        match v {
            Value::Bytes(b) => String::from_utf8(b.clone()).expect("utf8"),
            other => panic!("expected a string, found {other:?}"),
        }
    }

    #[test]
    fn frame_transform_descriptor_names_its_files_and_fields() {
        let set = decode(&frame_transform_schema());
        let files: Vec<Vec<(u32, Value)>> = set
            .iter()
            .map(|(n, v)| {
                assert_eq!(*n, 1, "FileDescriptorSet.file");
                let Value::Bytes(b) = v else { panic!("file") };
                decode(b)
            })
            .collect();
        let names: Vec<String> = files.iter().map(|f| text(&f[0].1)).collect();
        assert_eq!(
            names,
            [
                "google/protobuf/timestamp.proto",
                "foxglove/Vector3.proto",
                "foxglove/Quaternion.proto",
                "foxglove/FrameTransform.proto"
            ]
        );
        let ft = &files[3];
        let deps: Vec<String> = ft
            .iter()
            .filter(|(n, _)| *n == 3)
            .map(|(_, v)| text(v))
            .collect();
        assert_eq!(deps.len(), 3);
        let Some((_, Value::Bytes(message))) = ft.iter().find(|(n, _)| *n == 4) else {
            panic!("message_type")
        };
        let message = decode(message);
        assert_eq!(text(&message[0].1), "FrameTransform");
        let fields: Vec<(String, u64)> = message[1..]
            .iter()
            .map(|(_, v)| {
                let Value::Bytes(b) = v else { panic!("field") };
                let d = decode(b);
                let number = d.iter().find(|(n, _)| *n == 3).map(|(_, v)| v.clone());
                let Some(Value::Varint(number)) = number else {
                    panic!("number")
                };
                (text(&d[0].1), number)
            })
            .collect();
        assert_eq!(
            fields,
            [
                ("timestamp".to_string(), 1),
                ("parent_frame_id".to_string(), 2),
                ("child_frame_id".to_string(), 3),
                ("translation".to_string(), 4),
                ("rotation".to_string(), 5)
            ]
        );
    }
}
